#include "tasks/robomimic.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sim/error.h"
#include "sim/pose.h"
#include "tasks/dataset.h"
#include "tasks/generate.h"
#include "tests/sim/test_assets.h"

namespace tudp::tasks {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_robomimic_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

// three tasks' train demos and one task's val demo, written once for the suite
struct Data {
  fs::path train, val;
};
const Data& data() {
  static const Data d = [] {
    Data out{scratch("train"), scratch("val")};
    GenerateOptions o;
    o.out = out.train;
    o.urdf = testing::panda_urdf();
    o.tasks = {"open_drawer", "close_jar", "push_buttons"};
    o.episodes = 1;
    o.write.image_size = 32;
    o.write.cameras = {"front", "wrist", "left_shoulder", "right_shoulder"};
    o.write.every_nth = 20;  // observations between keyframes too
    o.progress = false;
    generate_demos(o);
    o.out = out.val;
    o.split = Split::kVal;
    o.tasks = {"close_jar"};
    generate_demos(o);
    return out;
  }();
  return d;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// a dataset or attribute of the file, read back with the HDF5 C API in the type asked for
template <typename T>
std::vector<T> read_array(hid_t file, const std::string& path, hid_t type,
                          std::vector<hsize_t>* dims = nullptr) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(set, 0) << path;
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> d(static_cast<size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t x : d) n *= x;
  std::vector<T> out(n);
  EXPECT_GE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << path;
  H5Sclose(space);
  H5Dclose(set);
  if (dims) *dims = d;
  return out;
}

std::string string_attribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(attr, 0) << object << "@" << name;
  const hid_t type = H5Aget_type(attr);
  std::string s(H5Tget_size(type), '\0');
  H5Aread(attr, type, s.data());
  H5Tclose(type);
  H5Aclose(attr);
  return s.substr(0, s.find('\0'));
}

std::int64_t int_attribute(hid_t file, const std::string& object, const std::string& name) {
  const hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  std::int64_t v = -1;
  H5Aread(attr, H5T_NATIVE_INT64, &v);
  H5Aclose(attr);
  return v;
}

std::vector<std::string> mask(hid_t file, const std::string& key) {
  const hid_t set = H5Dopen2(file, ("mask/" + key).c_str(), H5P_DEFAULT);
  const hid_t type = H5Dget_type(set);
  const size_t width = H5Tget_size(type);
  const hid_t space = H5Dget_space(set);
  const auto n = static_cast<size_t>(H5Sget_simple_extent_npoints(space));
  std::string packed(n * width, '\0');
  H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data());
  std::vector<std::string> out;
  for (size_t i = 0; i < n; ++i) {
    const std::string s = packed.substr(i * width, width);
    out.push_back(s.substr(0, s.find('\0')));
  }
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(set);
  return out;
}

TEST(RobomimicTest, AThreeTaskExportReadsBackWithEveryFrameAndActionEqual) {
  const fs::path out = scratch("x") += ".hdf5";
  RobomimicOptions o;
  o.progress = false;
  const RobomimicSummary s = export_robomimic({data().train, data().val}, out, o);
  ASSERT_EQ(s.demos, 4);
  EXPECT_EQ(s.demos_per_mask.at("train"), 3);
  EXPECT_EQ(s.demos_per_mask.at("valid"), 1);
  EXPECT_EQ(s.demos_per_mask.at("close_jar"), 2);
  EXPECT_EQ(s.bytes, fs::file_size(out));

  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(mask(file, "train"), (std::vector<std::string>{"demo_0", "demo_1", "demo_2"}));
  EXPECT_EQ(mask(file, "valid"), (std::vector<std::string>{"demo_3"}));
  EXPECT_EQ(mask(file, "open_drawer"), (std::vector<std::string>{"demo_0"}));
  const auto env = nlohmann::json::parse(string_attribute(file, "data", "env_args"));
  EXPECT_EQ(env["env_kwargs"]["tasks"], (nlohmann::json{"open_drawer", "push_buttons", "close_jar"}));

  // the registry's order within each dataset, then the next dataset
  const std::vector<fs::path> episodes = {
      data().train / "open_drawer" / "episode0", data().train / "push_buttons" / "episode0",
      data().train / "close_jar" / "episode0", data().val / "close_jar" / "episode0"};
  int samples = 0, between = 0;
  for (size_t d = 0; d < episodes.size(); ++d) {
    const Episode e = read_episode(episodes[d]);
    const std::string demo = "data/demo_" + std::to_string(d);
    SCOPED_TRACE(demo);
    EXPECT_EQ(string_attribute(file, demo, "task"), e.meta.task);
    EXPECT_EQ(string_attribute(file, demo, "instruction"), e.meta.instructions.front());
    EXPECT_EQ(string_attribute(file, demo, "source"), e.meta.task + "/episode0");
    EXPECT_EQ(int_attribute(file, demo, "variation"), e.meta.variation);

    std::vector<hsize_t> dims;
    const auto actions = read_array<double>(file, demo + "/actions", H5T_NATIVE_DOUBLE, &dims);
    const auto frames = read_array<std::int64_t>(file, demo + "/obs/frame", H5T_NATIVE_INT64);
    const auto eef = read_array<double>(file, demo + "/obs/eef_pos", H5T_NATIVE_DOUBLE);
    const auto joints = read_array<double>(file, demo + "/obs/joint_pos", H5T_NATIVE_DOUBLE);
    const auto dones = read_array<std::int64_t>(file, demo + "/dones", H5T_NATIVE_INT64);
    ASSERT_EQ(dims, (std::vector<hsize_t>{frames.size(), 9}));
    EXPECT_EQ(int_attribute(file, demo, "num_samples"), static_cast<std::int64_t>(frames.size()));
    // every stored observation with a keyframe after it is a sample, in order
    size_t s_index = 0;
    for (size_t oi = 0; oi < e.observations.size(); ++oi) {
      const int frame = e.observations[oi].frame;
      const auto next = std::upper_bound(e.keyframes.begin(), e.keyframes.end(), frame);
      if (next == e.keyframes.end()) continue;
      ASSERT_LT(s_index, frames.size());
      EXPECT_EQ(frames[s_index], frame);
      if (std::find(e.keyframes.begin(), e.keyframes.end(), frame) == e.keyframes.end() && frame > 0)
        ++between;
      const auto want = e.actions[static_cast<size_t>(next - e.keyframes.begin())].to_array();
      for (size_t k = 0; k < 9; ++k) EXPECT_EQ(actions[s_index * 9 + k], want[k]) << "sample " << s_index;
      const sim::RobotFrame& f = e.frames[static_cast<size_t>(frame)];
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(eef[s_index * 3 + static_cast<size_t>(k)], f.X_WT.translation()[k]);
      for (int k = 0; k < 7; ++k) EXPECT_EQ(joints[s_index * 7 + static_cast<size_t>(k)], f.q[k]);
      EXPECT_EQ(dones[s_index], s_index + 1 == frames.size() ? 1 : 0);

      const ObservationImages images = load_observation(e, oi);
      for (size_t c = 0; c < e.meta.cameras.size(); ++c) {
        const std::string cam = demo + "/obs/" + e.meta.cameras[c];
        const auto rgb = read_array<std::uint8_t>(file, cam + "_rgb", H5T_NATIVE_UINT8, &dims);
        EXPECT_EQ(dims, (std::vector<hsize_t>{frames.size(), 32, 32, 3}));
        const auto depth = read_array<float>(file, cam + "_depth", H5T_NATIVE_FLOAT);
        const auto ids = read_array<std::int32_t>(file, cam + "_mask", H5T_NATIVE_INT32);
        const auto X = read_array<double>(file, cam + "_extrinsics", H5T_NATIVE_DOUBLE);
        const size_t px = 32 * 32;
        const auto& im = images.cameras[c];
        EXPECT_TRUE(
            std::equal(im.rgb.begin(), im.rgb.end(), rgb.begin() + static_cast<long>(s_index * px * 3)))
            << cam << "_rgb, sample " << s_index;
        EXPECT_TRUE(
            std::equal(im.depth.begin(), im.depth.end(), depth.begin() + static_cast<long>(s_index * px)))
            << cam << "_depth, sample " << s_index;
        EXPECT_TRUE(std::equal(im.mask.begin(), im.mask.end(), ids.begin() + static_cast<long>(s_index * px)))
            << cam << "_mask, sample " << s_index;
        EXPECT_TRUE(std::any_of(im.mask.begin(), im.mask.end(), [](std::int32_t id) { return id != 0; }));
        const Eigen::Matrix4d want_X = e.observations[oi].cameras[c].X_WC.matrix();
        for (int r = 0; r < 4; ++r)
          for (int k = 0; k < 4; ++k)
            EXPECT_EQ(X[s_index * 16 + static_cast<size_t>(r * 4 + k)], want_X(r, k));
      }
      ++s_index;
    }
    EXPECT_EQ(s_index, frames.size());
    samples += static_cast<int>(frames.size());
  }
  EXPECT_GT(between, 0) << "--every-nth observations are samples too";
  EXPECT_EQ(samples, s.samples);
  H5Fclose(file);
}

TEST(RobomimicTest, TheSameDatasetsGiveTheSameBytesCompressedOrNot) {
  RobomimicOptions o;
  o.progress = false;
  const fs::path a = scratch("a") += ".hdf5", b = scratch("b") += ".hdf5", raw = scratch("raw") += ".hdf5";
  export_robomimic({data().train}, a, o);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a timestamp would differ now
  export_robomimic({data().train}, b, o);
  EXPECT_EQ(bytes_of(a), bytes_of(b));
  o.compression = 0;
  export_robomimic({data().train}, raw, o);
  EXPECT_GT(fs::file_size(raw), fs::file_size(a));
  // chunked and deflated or contiguous, the arrays read back the same
  const hid_t fa = H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t fr = H5Fopen(raw.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  for (const std::string set : {"data/demo_1/obs/wrist_rgb", "data/demo_2/obs/front_mask"})
    EXPECT_EQ(read_array<std::uint16_t>(fa, set, H5T_NATIVE_UINT16),
              read_array<std::uint16_t>(fr, set, H5T_NATIVE_UINT16))
        << set;
  EXPECT_EQ(read_array<float>(fa, "data/demo_0/obs/front_depth", H5T_NATIVE_FLOAT),
            read_array<float>(fr, "data/demo_0/obs/front_depth", H5T_NATIVE_FLOAT));
  H5Fclose(fa);
  H5Fclose(fr);
}

TEST(RobomimicTest, BadInputIsNamedAndLeavesAnExistingFileUntouched) {
  RobomimicOptions o;
  o.progress = false;
  const fs::path out = scratch("keep") += ".hdf5";
  { std::ofstream(out) << "an older export"; }
  auto expect_error = [&](const std::vector<fs::path>& in, const RobomimicOptions& opts,
                          const std::string& text) {
    try {
      export_robomimic(in, out, opts);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_EQ(bytes_of(out), "an older export");
    EXPECT_FALSE(fs::exists(fs::path(out) += ".tmp"));
  };
  expect_error({"/nonexistent/data"}, o, "dataset '/nonexistent/data': no such directory");
  RobomimicOptions turn_tap = o;
  turn_tap.tasks = {"turn_tap"};
  expect_error({data().train}, turn_tap, "no complete episodes of the tasks asked for");
  RobomimicOptions unknown = o;
  unknown.tasks = {"frobnicate"};
  expect_error({data().train}, unknown, "frobnicate");
  RobomimicOptions level = o;
  level.compression = 10;
  expect_error({data().train}, level, "--compression 10");
  // an episode whose images are broken: named, and the half-written file removed
  const fs::path broken = scratch("broken");
  fs::copy(data().train, broken, fs::copy_options::recursive);
  { std::ofstream(broken / "close_jar" / "episode0" / "wrist_rgb" / "0.png") << "not a png"; }
  expect_error({broken}, o, "wrist_rgb");
}

}  // namespace
}  // namespace tudp::tasks
