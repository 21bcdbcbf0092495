#include "tests/policy/train_fixture.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>

#include "eval/observations.h"
#include "sim/rng.h"
#include "tasks/env.h"
#include "tasks/generate.h"
#include "tests/sim/test_assets.h"

namespace tudp::policy::train_fixture {

namespace fs = std::filesystem;

namespace {

// `episodes` scripted demos of open_drawer's `split`, front and wrist cameras at 64 px, in a folder
// of this process named after `name`
fs::path make_demos(const std::string& name, tasks::Split split, int episodes) {
  const fs::path d = fs::temp_directory_path() / ("tudp_train_test_" + name + "_" + std::to_string(getpid()));
  tasks::GenerateOptions o;
  o.out = d;
  o.urdf = testing::panda_urdf();
  o.tasks = {"open_drawer"};
  o.split = split;
  o.episodes = episodes;
  o.workers = 2;
  o.write.image_size = 64;
  o.write.cameras = {"front", "wrist"};
  o.progress = false;
  tasks::generate_demos(o);
  return d;
}

}  // namespace

const fs::path& dataset() {
  static const fs::path dir = make_demos("data", tasks::Split::kTrain, 10);
  return dir;
}

const fs::path& val_dataset() {
  static const fs::path dir = make_demos("val", tasks::Split::kVal, 5);
  return dir;
}

PolicyConfig small_config(const std::string& method, int steps) {
  PolicyConfig c;
  c.model.cameras = {"front", "wrist"};
  c.model.image_size = 64;
  c.model.encoder_size = 32;
  c.train.method = parse_method(method);
  c.train.steps = steps;
  c.train.batch = 16;
  c.train.lr = 1e-3;
  c.train.checkpoint_every = 1000000;
  c.train.log_every = 5;
  c.train.threads = 1;  // ctest runs two tests at once on the 2 cores: one thread each, none oversubscribed
  c.train.device = "cpu";
  return c;
}

eval::SampleOptions sample_options(bool object_masks) {
  eval::SampleOptions o;
  o.cameras = {"front", "wrist"};
  o.image_size = 64;
  if (object_masks) {
    o.object_ids_from = tasks::first_object_id(
        std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(testing::panda_urdf())));
  }
  return o;
}

std::vector<Sample> samples() {
  return eval::load_training_samples(dataset(), sample_options());
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tudp_train_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double median_error(Policy& p, const std::vector<Sample>& data) {
  std::vector<double> errors;
  for (size_t i = 0; i < data.size(); ++i) {
    errors.push_back((p.act(data[i].observation, Seed{i}).action.position - data[i].target.position).norm());
  }
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
  return errors[errors.size() / 2];
}

}  // namespace tudp::policy::train_fixture
