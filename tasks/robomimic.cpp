#include "tasks/robomimic.h"

#include <hdf5.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>

#include "sim/error.h"
#include "sim/files.h"
#include "sim/pose.h"
#include "sim/progress.h"
#include "tasks/dataset.h"
#include "tasks/registry.h"

namespace tudp::tasks {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// one HDF5 identifier, closed with its own close function
class H5Handle {
 public:
  H5Handle(hid_t id, herr_t (*closer)(hid_t), const std::string& what) : id_(id), close_(closer) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot create " + what);
  }
  H5Handle(H5Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle& operator=(H5Handle&&) = delete;
  ~H5Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  // closes now and reports the failure (a file's last bytes are written on close)
  void close(const std::string& what) {
    const herr_t status = close_(id_);
    id_ = -1;
    if (status < 0) throw std::runtime_error("HDF5: cannot close " + what);
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot write " + what);
}

// no modification times in object headers: the same input gives the same bytes
H5Handle untimed(hid_t property_class, const std::string& what) {
  H5Handle p(H5Pcreate(property_class), H5Pclose, what);
  check(H5Pset_obj_track_times(p.get(), 0), what);
  return p;
}

H5Handle make_group(hid_t parent, const std::string& name) {
  const H5Handle gcpl = untimed(H5P_GROUP_CREATE, "group properties");
  return H5Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
                  "group " + name);
}

H5Handle fixed_string_type(size_t size) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), std::max<size_t>(size, 1)), "string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "string type");
  return type;
}

void string_attribute(hid_t object, const std::string& name, const std::string& value) {
  const H5Handle type = fixed_string_type(value.size());
  const H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  const H5Handle attr(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Aclose, "attribute " + name);
  check(H5Awrite(attr.get(), type.get(), value.data()), "attribute " + name);
}

void int_attribute(hid_t object, const std::string& name, std::int64_t value) {
  const H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  const H5Handle attr(H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Aclose, "attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &value), "attribute " + name);
}

// A dataset of `dims` elements of `file_type` from `data` (in `memory_type`); chunked one sample (the
// first dimension) per chunk and deflated at `level`, or contiguous for level 0
void write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data, int level) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  const H5Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                       "dataspace of " + name);
  const H5Handle dcpl = untimed(H5P_DATASET_CREATE, "dataset properties");
  if (level > 0 && count > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), name);
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(level)), name);
  }
  const H5Handle set(
      H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, "dataset " + name);
  if (count > 0) check(H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}

template <typename T>
void write_array(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                 const std::vector<hsize_t>& dims, const std::vector<T>& data, int level) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count != data.size()) throw std::logic_error("write_array " + name + ": size does not match dims");
  write_dataset(parent, name, file_type, memory_type, dims, data.data(), level);
}

void write_f64(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims,
               const std::vector<double>& data) {
  write_array(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, data, 0);
}

void write_names(hid_t parent, const std::string& name, const std::vector<std::string>& names) {
  size_t width = 1;
  for (const auto& n : names) width = std::max(width, n.size());
  std::vector<char> packed(names.size() * width, '\0');
  for (size_t i = 0; i < names.size(); ++i) std::copy(names[i].begin(), names[i].end(), &packed[i * width]);
  const H5Handle type = fixed_string_type(width);
  write_dataset(parent, name, type.get(), type.get(), {names.size()}, packed.data(), 0);
}

void push_pose_matrix(std::vector<double>& out, const sim::Pose& X) {
  const Eigen::Matrix4d m = X.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(m(r, c));
}

// the samples of one episode: the stored observations with a keyframe after them
std::vector<size_t> sample_observations(const Episode& e) {
  std::vector<size_t> out;
  for (size_t i = 0; i < e.observations.size(); ++i)
    if (std::upper_bound(e.keyframes.begin(), e.keyframes.end(), e.observations[i].frame) !=
        e.keyframes.end())
      out.push_back(i);
  return out;
}

// one episode as data/<name>; returns its sample count
size_t write_demo(hid_t data, const std::string& name, const Episode& e, int level) {
  const std::vector<size_t> samples = sample_observations(e);
  const hsize_t n = samples.size();
  const H5Handle demo = make_group(data, name);
  int_attribute(demo.get(), "num_samples", static_cast<std::int64_t>(n));
  string_attribute(demo.get(), "task", e.meta.task);
  int_attribute(demo.get(), "variation", e.meta.variation);
  string_attribute(demo.get(), "instruction", e.meta.instructions.empty() ? "" : e.meta.instructions.front());
  string_attribute(demo.get(), "instructions", json(e.meta.instructions).dump());
  string_attribute(demo.get(), "split", to_string(e.meta.split));
  int_attribute(demo.get(), "episode", e.meta.index);
  string_attribute(demo.get(), "seed", std::to_string(e.meta.seed.value));
  // the episode folder within its dataset (`demos --out`), as <task>/episode<k>
  string_attribute(demo.get(), "source", (fs::path(e.meta.task) / e.dir.filename()).string());

  std::vector<double> actions, rewards, eef_pos, eef_quat, gripper_open, gripper_qpos, joint_pos, joint_vel;
  std::vector<std::int64_t> dones, frames;
  for (size_t s = 0; s < samples.size(); ++s) {
    const int frame = e.observations[samples[s]].frame;
    const auto next = std::upper_bound(e.keyframes.begin(), e.keyframes.end(), frame);
    const auto a = e.actions[static_cast<size_t>(next - e.keyframes.begin())].to_array();
    actions.insert(actions.end(), a.begin(), a.end());
    const bool last = s + 1 == samples.size();
    rewards.push_back(last ? 1.0 : 0.0);
    dones.push_back(last ? 1 : 0);
    frames.push_back(frame);
    const sim::RobotFrame& f = e.frames.at(static_cast<size_t>(frame));
    const Vec3 p = f.X_WT.translation();
    const auto q = sim::quat_to_xyzw(sim::Quat(f.X_WT.linear()));
    eef_pos.insert(eef_pos.end(), {p.x(), p.y(), p.z()});
    eef_quat.insert(eef_quat.end(), q.begin(), q.end());
    gripper_open.push_back(f.gripper_open ? 1.0 : 0.0);
    gripper_qpos.insert(gripper_qpos.end(), {f.finger_q[0], f.finger_q[1]});
    joint_pos.insert(joint_pos.end(), f.q.data(), f.q.data() + f.q.size());
    joint_vel.insert(joint_vel.end(), f.qd.data(), f.qd.data() + f.qd.size());
  }
  write_f64(demo.get(), "actions", {n, 9}, actions);
  write_f64(demo.get(), "rewards", {n}, rewards);
  write_array(demo.get(), "dones", H5T_STD_I64LE, H5T_NATIVE_INT64, {n}, dones, 0);

  const H5Handle obs = make_group(demo.get(), "obs");
  const hsize_t joints = n > 0 ? joint_pos.size() / n : 0;
  write_f64(obs.get(), "eef_pos", {n, 3}, eef_pos);
  write_f64(obs.get(), "eef_quat", {n, 4}, eef_quat);
  write_f64(obs.get(), "gripper_open", {n, 1}, gripper_open);
  write_f64(obs.get(), "gripper_qpos", {n, 2}, gripper_qpos);
  write_f64(obs.get(), "joint_pos", {n, joints}, joint_pos);
  write_f64(obs.get(), "joint_vel", {n, joints}, joint_vel);
  write_array(obs.get(), "frame", H5T_STD_I64LE, H5T_NATIVE_INT64, {n}, frames, 0);

  const hsize_t size = static_cast<hsize_t>(e.meta.image_size);
  const size_t pixels = static_cast<size_t>(size * size);
  std::vector<std::vector<ObservationImages::Camera>> images;  // [sample][camera]
  for (size_t index : samples) images.push_back(load_observation(e, index).cameras);
  for (size_t c = 0; c < e.meta.cameras.size(); ++c) {
    const std::string& cam = e.meta.cameras[c];
    std::vector<std::uint8_t> rgb;
    std::vector<float> depth;
    std::vector<std::uint16_t> mask;
    std::vector<double> intrinsics, extrinsics;
    for (size_t s = 0; s < samples.size(); ++s) {
      const ObservationImages::Camera& im = images[s].at(c);
      rgb.insert(rgb.end(), im.rgb.begin(), im.rgb.end());
      depth.insert(depth.end(), im.depth.begin(), im.depth.end());
      for (size_t i = 0; i < pixels; ++i) mask.push_back(static_cast<std::uint16_t>(im.mask[i]));
      const CameraRecord& r = e.observations[samples[s]].cameras.at(c);
      intrinsics.insert(intrinsics.end(), {r.K.fx, 0.0, r.K.cx, 0.0, r.K.fy, r.K.cy, 0.0, 0.0, 1.0});
      push_pose_matrix(extrinsics, r.X_WC);
    }
    write_array(obs.get(), cam + "_rgb", H5T_STD_U8LE, H5T_NATIVE_UINT8, {n, size, size, 3}, rgb, level);
    write_array(obs.get(), cam + "_depth", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {n, size, size, 1}, depth,
                level);
    write_array(obs.get(), cam + "_mask", H5T_STD_U16LE, H5T_NATIVE_UINT16, {n, size, size, 1}, mask, level);
    write_f64(obs.get(), cam + "_intrinsics", {n, 3, 3}, intrinsics);
    write_f64(obs.get(), cam + "_extrinsics", {n, 4, 4}, extrinsics);
  }
  return samples.size();
}

// the episodes to export, in order, and the tasks they hold
struct Inputs {
  std::vector<fs::path> episodes;
  std::vector<std::string> tasks;  // registry order, each once
};

Inputs find_inputs(const std::vector<fs::path>& datasets, const RobomimicOptions& o) {
  if (datasets.empty()) throw InputError("export: expected at least one dataset folder");
  std::vector<const Task*> wanted;
  if (o.tasks.empty()) {
    wanted = all_tasks();
  } else {
    for (const auto& t : o.tasks) wanted.push_back(&find_task(t));
  }
  Inputs in;
  std::set<std::string> seen;
  for (const fs::path& d : datasets) {
    if (!fs::is_directory(d)) throw InputError("dataset '" + d.string() + "': no such directory");
    size_t before = in.episodes.size();
    for (const Task* t : wanted) {
      const auto found = list_episodes(d, t->name());
      if (!found.empty()) seen.insert(t->name());
      in.episodes.insert(in.episodes.end(), found.begin(), found.end());
    }
    if (in.episodes.size() == before)
      throw InputError("dataset '" + d.string() + "': no complete episodes" +
                       (o.tasks.empty() ? std::string() : " of the tasks asked for") +
                       " (expected DIR/<task>/episode<k>, as `tudp-bench demos` writes)");
  }
  for (const Task* t : all_tasks())  // the registry's order, whatever the datasets' order
    if (seen.count(t->name())) in.tasks.push_back(t->name());
  return in;
}

const char* mask_name(Split s) {
  switch (s) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "valid";
    case Split::kTest:
      return "test";
  }
  return "train";
}

}  // namespace

RobomimicSummary export_robomimic(const std::vector<fs::path>& datasets, const fs::path& out,
                                  const RobomimicOptions& o) {
  if (o.compression < 0 || o.compression > 9)
    throw InputError("--compression " + std::to_string(o.compression) + ": expected a gzip level 0-9");
  const Inputs in = find_inputs(datasets, o);
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(parent))
    throw InputError("--out '" + out.string() + "': the directory '" + parent.string() + "' does not exist");
  if (fs::is_directory(out))
    throw InputError("--out '" + out.string() + "': is a directory, expected a file");

  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are reported as exceptions, not printed
  fs::path tmp = out;
  tmp += ".tmp";
  RobomimicSummary summary;
  std::map<std::string, std::vector<std::string>> masks;
  try {
    const H5Handle fcpl = untimed(H5P_FILE_CREATE, "file properties");
    const std::string tmp_name = tmp.string();
    H5Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose, tmp_name);
    {
      const H5Handle data = make_group(file.get(), "data");
      ProgressOptions shown;
      shown.mode = o.progress ? ProgressMode::kAuto : ProgressMode::kQuiet;
      Progress progress("export", "demos", static_cast<std::int64_t>(in.episodes.size()), 0, shown);
      int image_size = 0;
      std::vector<std::string> cameras;
      for (const fs::path& dir : in.episodes) {
        const Episode e = read_episode(dir);
        if (summary.demos == 0) {
          image_size = e.meta.image_size;
          cameras = e.meta.cameras;
        } else if (e.meta.image_size != image_size || e.meta.cameras != cameras) {
          throw InputError("episode '" + dir.string() +
                           "': its cameras or image size differ from the first episode's (" +
                           std::to_string(image_size) + " px); one file holds one camera layout");
        }
        const std::string name = "demo_" + std::to_string(summary.demos);
        summary.samples += static_cast<int>(write_demo(data.get(), name, e, o.compression));
        masks[mask_name(e.meta.split)].push_back(name);
        masks[e.meta.task].push_back(name);
        ++summary.demos;
        progress.update(summary.demos);
      }
      progress.finish();
      int_attribute(data.get(), "total", summary.samples);
      const json env_args = {{"env_name", "tudp-bench"},
                             {"type", "tudp-bench"},
                             {"env_kwargs",
                              {{"tasks", in.tasks},
                               {"cameras", cameras},
                               {"image_size", image_size},
                               {"control_rate_hz", 20},
                               {"action_layout", "x y z qx qy qz qw gripper_open ignore_collisions"},
                               {"action_space", "keyframe"}}}};
      string_attribute(data.get(), "env_args", env_args.dump());
    }
    {
      const H5Handle mask = make_group(file.get(), "mask");
      for (const auto& [key, names] : masks) {
        write_names(mask.get(), key, names);
        summary.demos_per_mask[key] = static_cast<int>(names.size());
      }
    }
    file.close(tmp_name);
    fs::rename(tmp, out);
  } catch (const std::exception& ex) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    if (dynamic_cast<const InputError*>(&ex)) throw;
    throw InputError("export to '" + out.string() + "': " + ex.what());
  }
  summary.bytes = fs::file_size(out);
  return summary;
}

}  // namespace tudp::tasks
