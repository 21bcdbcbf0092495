#!/usr/bin/env python3
"""Reads the HDF5 files `tudp-bench export --format robomimic` writes, with the standard library alone
(NumPy arrays where NumPy is installed, nested lists otherwise); h5py reads the same files.

    import sys; sys.path.insert(0, "tools")
    from robomimic_reader import File
    f = File("demos.hdf5")
    demo = f["data/demo_0"]
    print(demo.attrs["instruction"], demo["actions"].shape, f["mask/train"].read())
    rgb = demo["obs/front_rgb"][0]  # the first sample's front image, (128, 128, 3) uint8

It knows the part of HDF5 that libhdf5 writes by default (superblock 0, version 1 object headers,
symbol-table groups, contiguous or chunked datasets, deflate): what the export produces, not every
HDF5 file. As a command:

    python3 tools/robomimic_reader.py FILE                       the tree, shapes and attributes
    python3 tools/robomimic_reader.py FILE --verify DATASET...   every sample against the episode
                                                                 folders it came from (JSON + PNG)
"""
import json
import mmap
import os
import struct
import sys
import zlib

try:
    if os.environ.get("ROBOMIMIC_READER_NO_NUMPY"):  # what the tests set to try both paths
        raise ImportError
    import numpy
except ImportError:  # the reader works without it
    numpy = None

SIGNATURE = b"\x89HDF\r\n\x1a\n"


class FormatError(Exception):
    pass


class _Reader:
    """The file's bytes and its sizes of offsets and lengths."""

    def __init__(self, path):
        with open(path, "rb") as fh:  # mapped: an 18-task export is hundreds of MB
            self.buf = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
        self.path = path
        base = None
        for at in (0, 512, 1024, 2048, 4096):
            if self.buf[at:at + 8] == SIGNATURE:
                base = at
                break
        if base is None:
            raise FormatError(f"{path}: not an HDF5 file (no signature)")
        version = self.buf[base + 8]
        if version not in (0, 1):
            raise FormatError(f"{path}: superblock version {version}; this reader knows 0 and 1 "
                              "(libhdf5's default, which tudp-bench writes)")
        self.so, self.sl = self.buf[base + 13], self.buf[base + 14]
        at = base + 24 + (4 if version == 1 else 0)
        self.base = self.offset(at)
        at += 4 * self.so
        self.root = self.symbol_entry(at)[1]

    def u(self, at, size):
        return int.from_bytes(self.buf[at:at + size], "little")

    def offset(self, at):
        return self.u(at, self.so)

    def length(self, at):
        return self.u(at, self.sl)

    def symbol_entry(self, at):
        """(link name offset, object header address)"""
        return self.length(at), self.offset(at + self.so)

    def messages(self, address):
        """(type, data offset, size) of every message of the object header at `address`"""
        if self.buf[address] != 1:
            raise FormatError(f"{self.path}: object header version {self.buf[address]} at {address}; "
                              "this reader knows version 1")
        count = self.u(address + 2, 2)
        blocks = [(address + 16, self.u(address + 8, 4))]
        out = []
        while blocks and len(out) < count:
            at, size = blocks.pop(0)
            end = at + size
            while at + 8 <= end and len(out) < count:
                mtype, msize = self.u(at, 2), self.u(at + 2, 2)
                out.append((mtype, at + 8, msize))
                if mtype == 0x10:  # continuation: more messages elsewhere
                    blocks.append((self.offset(at + 8), self.length(at + 8 + self.so)))
                at += 8 + msize
        return out

    def heap_name(self, heap, offset):
        if self.buf[heap:heap + 4] != b"HEAP":
            raise FormatError(f"{self.path}: no local heap at {heap}")
        data = self.offset(heap + 8 + 2 * self.sl)
        start = data + offset
        return self.buf[start:self.buf.find(b"\0", start)].decode()

    def group_children(self, btree, heap):
        """{name: object header address} of a symbol-table group"""
        out = {}
        for snod in self.btree_children(btree, 0):
            if self.buf[snod:snod + 4] != b"SNOD":
                raise FormatError(f"{self.path}: no symbol table node at {snod}")
            entry = 8 + 2 * self.so  # size of a symbol table entry: 2 offsets, 4 + 4 bytes, 16 scratch
            for i in range(self.u(snod + 6, 2)):
                name_offset, header = self.symbol_entry(snod + 8 + i * (entry + 16))
                out[self.heap_name(heap, name_offset)] = header
        return out

    def btree_children(self, node, node_type, key_size=None):
        """the leaves' children of a version 1 B-tree (with their keys for chunk trees)"""
        if self.buf[node:node + 4] != b"TREE":
            raise FormatError(f"{self.path}: no B-tree node at {node}")
        if self.buf[node + 4] != node_type:
            raise FormatError(f"{self.path}: B-tree node at {node} is of type {self.buf[node + 4]}")
        level, used = self.buf[node + 5], self.u(node + 6, 2)
        key_size = self.sl if key_size is None else key_size
        at = node + 8 + 2 * self.so
        out = []
        for i in range(used):
            key_at = at + i * (key_size + self.so)
            child = self.offset(key_at + key_size)
            if level > 0:
                out.extend(self.btree_children(child, node_type, key_size))
            elif node_type == 0:
                out.append(child)
            else:
                out.append((key_at, child))
        return out


def _datatype(r, at):
    """(kind, size, struct code, numpy dtype string) of a datatype message"""
    cls, bits, size = r.buf[at] & 0x0F, r.buf[at + 1], r.u(at + 4, 4)
    order = ">" if bits & 1 else "<"
    if cls == 0:
        code = {1: "b", 2: "h", 4: "i", 8: "q"}[size]
        if not bits & 0x08:
            code = code.upper()
        return "int", size, order + code, order + ("i" if bits & 0x08 else "u") + str(size)
    if cls == 1:
        return "float", size, order + {2: "e", 4: "f", 8: "d"}[size], order + "f" + str(size)
    if cls == 3:
        return "string", size, None, "S" + str(size)
    raise FormatError(f"{r.path}: datatype class {cls}; this reader knows integers, floats and strings")


def _dataspace(r, at):
    version, rank, flags = r.buf[at], r.buf[at + 1], r.buf[at + 2]
    first = at + (8 if version == 1 else 4)
    if version == 2 and r.buf[at + 3] == 0:
        return ()
    return tuple(r.length(first + i * r.sl) for i in range(rank))


def _decode(r, dtype, raw, shape):
    kind, size, code, npdtype = dtype
    count = 1
    for d in shape:
        count *= d
    if numpy is not None:
        a = numpy.frombuffer(raw, dtype=npdtype, count=count)
        return a.reshape(shape) if shape else a[0]
    if kind == "string":
        flat = [raw[i * size:(i + 1) * size].rstrip(b"\0") for i in range(count)]
    else:
        flat = list(struct.unpack(f"{code[0]}{count}{code[1]}", raw[:count * size]))
    if not shape:
        return flat[0]
    for d in reversed(shape[1:]):
        flat = [flat[i:i + d] for i in range(0, len(flat), d)]
    return flat


def _attributes(r, messages):
    out = {}
    for mtype, at, _ in messages:
        if mtype != 0x0C:
            continue
        version = r.buf[at]
        name_size, type_size, space_size = r.u(at + 2, 2), r.u(at + 4, 2), r.u(at + 6, 2)
        pad = (lambda n: (n + 7) // 8 * 8) if version == 1 else (lambda n: n)
        at += 8 + (1 if version == 3 else 0)
        name = r.buf[at:at + name_size].rstrip(b"\0").decode()
        at += pad(name_size)
        dtype = _datatype(r, at)
        at += pad(type_size)
        shape = _dataspace(r, at)
        at += pad(space_size)
        value = _decode(r, dtype, r.buf[at:], shape)
        if dtype[0] == "string" and not shape:
            value = bytes(value).rstrip(b"\0").decode()
        elif numpy is not None and not shape:
            value = value.item()
        out[name] = value
    return out


class Dataset:
    def __init__(self, r, name, messages):
        self._r, self.name = r, name
        self.attrs = _attributes(r, messages)
        self._filters, self._layout = [], None
        for mtype, at, _ in messages:
            if mtype == 0x01:
                self.shape = _dataspace(r, at)
            elif mtype == 0x03:
                self._dtype = _datatype(r, at)
            elif mtype == 0x08:
                self._layout = at
            elif mtype == 0x0B:
                self._filters = self._filter_ids(at)
        self.dtype = self._dtype[3]

    def _filter_ids(self, at):
        r = self._r
        version, count = r.buf[at], r.buf[at + 1]
        at += 8 if version == 1 else 2
        ids = []
        for _ in range(count):
            fid = r.u(at, 2)
            name_length = r.u(at + 2, 2) if version == 1 or fid >= 256 else 0
            at += 2 + (2 if version == 1 or fid >= 256 else 0)
            values = r.u(at + 2, 2)
            at += 4 + ((name_length + 7) // 8 * 8 if version == 1 else name_length)
            at += 4 * values + (4 if version == 1 and values % 2 else 0)
            ids.append(fid)
        return ids

    def _bytes(self):
        r, at = self._r, self._layout
        size = self._dtype[1]
        count = 1
        for d in self.shape:
            count *= d
        if r.buf[at] != 3:
            raise FormatError(f"{r.path}: {self.name}: layout version {r.buf[at]}; this reader knows 3")
        cls = r.buf[at + 1]
        if cls == 0:
            return r.buf[at + 4:at + 4 + r.u(at + 2, 2)]
        if cls == 1:
            address = r.offset(at + 2)
            if address == (1 << (8 * r.so)) - 1:  # never written
                return bytes(count * size)
            return r.buf[address:address + count * size]
        if cls != 2:
            raise FormatError(f"{r.path}: {self.name}: layout class {cls}")
        rank = r.buf[at + 2] - 1
        btree = r.offset(at + 3)
        chunk = [r.u(at + 3 + r.so + 4 * i, 4) for i in range(rank)]
        out = bytearray(count * size)
        key_size = 8 + 8 * (rank + 1)
        for key_at, address in r.btree_children(btree, 1, key_size):
            nbytes, mask = r.u(key_at, 4), r.u(key_at + 4, 4)
            origin = [r.u(key_at + 8 + 8 * i, 8) for i in range(rank)]
            data = r.buf[address:address + nbytes]
            for i, fid in reversed(list(enumerate(self._filters))):
                if mask & (1 << i):
                    continue
                if fid != 1:
                    raise FormatError(f"{r.path}: {self.name}: filter {fid}; this reader knows deflate (1)")
                data = zlib.decompress(data)
            self._place(out, data, origin, chunk, size)
        return bytes(out)

    def _place(self, out, data, origin, chunk, size):
        """copies a chunk into the array's bytes (the chunk's trailing dimensions that span the
        array's are copied as one block)"""
        shape, rank = self.shape, len(self.shape)
        dst_stride, src_stride = [size] * rank, [size] * rank
        for d in range(rank - 2, -1, -1):
            dst_stride[d] = dst_stride[d + 1] * shape[d + 1]
            src_stride[d] = src_stride[d + 1] * chunk[d + 1]
        extent = [min(chunk[d], shape[d] - origin[d]) for d in range(rank)]
        block = rank - 1
        while block > 0 and chunk[block] == shape[block]:
            block -= 1
        length = extent[block] * src_stride[block]

        def walk(dim, src, dst):
            if dim == block:
                out[dst:dst + length] = data[src:src + length]
                return
            for i in range(extent[dim]):
                walk(dim + 1, src + i * src_stride[dim], dst + i * dst_stride[dim])

        walk(0, 0, sum(origin[d] * dst_stride[d] for d in range(rank)))

    def read(self):
        """the whole array (NumPy's where installed, else nested lists; strings as bytes)"""
        return _decode(self._r, self._dtype, self._bytes(), self.shape)

    def __getitem__(self, index):
        if index is Ellipsis or index == () or index == slice(None):
            return self.read()
        if isinstance(index, int) and self.shape:
            n = self.shape[0]
            if not -n <= index < n:
                raise IndexError(f"{self.name}: index {index} of {n}")
            return self.read()[index]
        raise TypeError(f"{self.name}: index with an int, [:] or [()]")

    def __len__(self):
        return self.shape[0] if self.shape else 1


class Group:
    def __init__(self, r, name, messages):
        self._r, self.name = r, name
        self.attrs = _attributes(r, messages)
        table = [at for mtype, at, _ in messages if mtype == 0x11]
        if not table:
            raise FormatError(f"{r.path}: {name or '/'}: a group without a symbol table; this reader "
                              "knows libhdf5's default (old-style) groups")
        self._children = r.group_children(r.offset(table[0]), r.offset(table[0] + r.so))

    def keys(self):
        return list(self._children)

    def items(self):
        return [(k, self[k]) for k in self.keys()]

    def __contains__(self, path):
        try:
            self[path]
            return True
        except KeyError:
            return False

    def __getitem__(self, path):
        head, _, rest = path.strip("/").partition("/")
        if head not in self._children:
            raise KeyError(f"{self.name}/{head}: no such member (there are {', '.join(self.keys())})")
        child = _open(self._r, f"{self.name}/{head}", self._children[head])
        return child[rest] if rest else child


def _open(r, name, address):
    messages = r.messages(address)
    if any(mtype == 0x11 for mtype, _, _ in messages):
        return Group(r, name, messages)
    return Dataset(r, name, messages)


class File(Group):
    def __init__(self, path):
        r = _Reader(path)
        super().__init__(r, "", r.messages(r.root))


# --- --verify: the export against the episode folders it came from -------------------------------

def _png(path):
    """(width, height, channels, bit depth, rows of samples) of a non-interlaced 8- or 16-bit PNG"""
    with open(path, "rb") as fh:
        data = fh.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise FormatError(f"{path}: not a PNG")
    at, idat = 8, b""
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color]
    if interlace:
        raise FormatError(f"{path}: interlaced")
    raw, bpp, stride = zlib.decompress(idat), channels * depth // 8, width * channels * depth // 8
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    if depth == 16:
        rows = [list(struct.unpack(f">{width * channels}H", row)) for row in rows]
    else:
        rows = [list(row) for row in rows]
    return width, height, channels, rows


def _flat(value):
    if numpy is not None and hasattr(value, "tolist"):
        value = value.tolist()
    while isinstance(value, list) and value and isinstance(value[0], list):
        value = [x for v in value for x in v]
    return value


def verify(path, datasets):
    """Compares every sample of the export with the episode folders (found by the demos' `source`
    attributes under `datasets`); returns the differences (empty: equal), the images checked and the
    demos read."""
    f = File(path)
    problems, checked = [], 0
    for name in sorted(f["data"].keys(), key=lambda n: int(n.split("_")[1])):
        demo = f["data"][name]
        src = None
        for root in datasets:  # the dataset folder holding this episode (its seed tells splits apart)
            candidate = os.path.join(root, demo.attrs["source"])
            meta_path = os.path.join(candidate, "meta.json")
            if os.path.exists(meta_path) and str(json.load(open(meta_path))["seed"]) == demo.attrs["seed"]:
                src = candidate
                break
        if src is None:
            problems.append(f"{name}: its episode {demo.attrs['source']} (seed {demo.attrs['seed']}) "
                            "is in none of the datasets given")
            continue
        meta = json.load(open(os.path.join(src, "meta.json")))
        low = json.load(open(os.path.join(src, "low_dim.json")))
        keys = low["keyframes"]
        obs = [o for o in low["observations"] if any(k > o["frame"] for k in keys)]
        frames = _flat(demo["obs/frame"].read())
        if frames != [o["frame"] for o in obs]:
            problems.append(f"{name}: frames {frames}, the episode's {[o['frame'] for o in obs]}")
            continue
        for key, want in (("task", meta["task"]), ("variation", meta["variation"]),
                          ("instruction", meta["instructions"][0])):
            if demo.attrs[key] != want:
                problems.append(f"{name}: attribute {key} {demo.attrs[key]!r}, the episode's {want!r}")
        actions, eef = _flat(demo["actions"].read()), _flat(demo["obs/eef_pos"].read())
        joints = _flat(demo["obs/joint_pos"].read())
        for s, o in enumerate(obs):
            target = low["actions"][next(i for i, k in enumerate(keys) if k > o["frame"])]
            if actions[9 * s:9 * s + 9] != target:
                problems.append(f"{name}: sample {s}: action {actions[9 * s:9 * s + 9]}, the episode's {target}")
            fr = low["frames"][o["frame"]]
            if eef[3 * s:3 * s + 3] != fr["tcp"][:3] or joints[7 * s:7 * s + 7] != fr["q"]:
                problems.append(f"{name}: sample {s}: the robot's state differs from frame {o['frame']}")
        for cam in meta["cameras"]:
            rgb, depth = demo[f"obs/{cam}_rgb"].read(), demo[f"obs/{cam}_depth"].read()
            mask = demo[f"obs/{cam}_mask"].read()
            for s, o in enumerate(obs):
                base = os.path.join(src, f"{cam}_%s", f"{o['frame']}.png")
                png_rgb = [x for row in _png(base % "rgb")[3] for x in row]
                png_depth = [x for row in _png(base % "depth")[3] for x in row]
                png_mask = [x for row in _png(base % "mask")[3] for x in row]
                got_depth = [round(d * 1000) for d in _flat(depth[s])]
                if _flat(rgb[s]) != png_rgb:
                    problems.append(f"{name}: sample {s}: {cam}_rgb differs from {base % 'rgb'}")
                if got_depth != png_depth:
                    problems.append(f"{name}: sample {s}: {cam}_depth differs from {base % 'depth'}")
                if _flat(mask[s]) != png_mask:
                    problems.append(f"{name}: sample {s}: {cam}_mask differs from {base % 'mask'}")
                checked += 3
    return problems, checked, len(f["data"].keys())


def _show(group, indent=""):
    for key, value in group.attrs.items():
        text = value if isinstance(value, (int, float)) else str(value)
        print(f"{indent}@{key} = {text[:100] if isinstance(text, str) else text}")
    for key, child in group.items():
        if isinstance(child, Group):
            print(f"{indent}{key}/")
            _show(child, indent + "  ")
        else:
            print(f"{indent}{key} {child.shape} {child.dtype}")


def main(argv):
    if len(argv) < 1 or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    try:
        if len(argv) >= 2 and argv[1] == "--verify":
            if len(argv) < 3:
                print("robomimic_reader: --verify needs the dataset folders", file=sys.stderr)
                return 2
            problems, checked, demos = verify(argv[0], argv[2:])
            for p in problems[:20]:
                print(p)
            print(f"{argv[0]}: {demos} demos, {checked} images checked against the episodes: "
                  f"{'equal' if not problems else str(len(problems)) + ' differences'}")
            return 0 if not problems else 1
        _show(File(argv[0]))
        return 0
    except (OSError, FormatError, KeyError) as e:
        print(f"robomimic_reader: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
