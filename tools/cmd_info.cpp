// `tudp-bench info`: the versions of every dependency, the headless renderer it would use, the cores.
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <LinearMath/btScalar.h>
#include <assimp/version.h>
#include <fcl/config.h>
#include <ompl/config.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>

#include "build_info.h"
#include "eval/machine.h"
#include "policy/torch_runtime.h"
#include "sim/egl_context.h"
#include "sim/error.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

nlohmann::json collect_info() {
  nlohmann::json j;
  j["tudp_bench"] = {{"version", build_info::kProjectVersion},
                     {"build_type", build_info::kBuildType},
                     {"compiler", build_info::kCompiler},
                     {"configured", build_info::kConfigureDate},
                     {"assets", assets_dir().string()}};
  const eval::Machine m = eval::describe_machine();
  j["machine"] = {
      {"cpu", m.cpu}, {"cores", m.cores}, {"memory_gib", m.memory_gib}, {"os", m.os}, {"kernel", m.kernel}};
  const int bullet = btGetVersion();
  j["dependencies"] = {
      {"bullet", std::to_string(bullet / 100) + "." + std::to_string(bullet % 100) +
                     (sizeof(btScalar) == 8 ? " (double)" : " (float)")},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"urdfdom", build_info::kUrdfdom},
      {"assimp", std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
                     std::to_string(aiGetVersionPatch())},
      {"fcl", FCL_VERSION},
      {"ompl", std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                   std::to_string(OMPL_PATCH_VERSION)},
      {"opencv", CV_VERSION},
      {"libtorch", policy::torch_version()},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"cli11", CLI11_VERSION},
      {"yaml_cpp", build_info::kYamlCpp},
  };
  j["torch"] = {{"threads", policy::torch_threads()},
                {"cuda", policy::cuda_available()},
                {"cuda_devices", policy::cuda_device_count()}};
  try {
    const auto ctx = sim::EglContext::create();
    const sim::EglInfo& e = ctx->info();
    j["renderer"] = {{"available", true},
                     {"egl_platform", e.platform},
                     {"egl_devices", e.devices},
                     {"egl_vendor", e.egl_vendor},
                     {"egl_version", e.egl_version},
                     {"gl_vendor", e.gl_vendor},
                     {"gl_renderer", e.gl_renderer},
                     {"gl_version", e.gl_version}};
  } catch (const InputError& e) {
    j["renderer"] = {{"available", false}, {"error", e.what()}};
  }
  return j;
}

int run_info(bool json) {
  const nlohmann::json j = collect_info();
  if (json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "tudp-bench " << j["tudp_bench"]["version"].get<std::string>() << " ("
            << j["tudp_bench"]["build_type"].get<std::string>() << ", "
            << j["tudp_bench"]["compiler"].get<std::string>() << ")\n";
  std::cout << "assets    " << j["tudp_bench"]["assets"].get<std::string>() << "\n";
  std::cout << "machine   " << eval::machine_summary(eval::describe_machine()) << "\n";
  std::cout << "dependencies\n";
  for (const auto& [name, version] : j["dependencies"].items()) {
    std::cout << "  " << name << std::string(15 - std::min<size_t>(14, name.size()), ' ')
              << version.get<std::string>() << "\n";
  }
  std::cout << "torch     " << j["torch"]["threads"].get<int>() << " thread(s), CUDA "
            << (j["torch"]["cuda"].get<bool>() ? "available" : "not available") << "\n";
  const auto& r = j["renderer"];
  if (r["available"].get<bool>()) {
    std::cout << "renderer  EGL " << r["egl_platform"].get<std::string>() << " platform ("
              << r["egl_vendor"].get<std::string>() << " " << r["egl_version"].get<std::string>()
              << "): " << r["gl_renderer"].get<std::string>() << ", OpenGL "
              << r["gl_version"].get<std::string>() << "\n";
  } else {
    std::cout << "renderer  unavailable: " << r["error"].get<std::string>() << "\n";
  }
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("info", "versions of every dependency, the headless renderer, the machine");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->callback([&action, json] { action = [json] { return run_info(*json); }; });
}

}  // namespace tudp::tools
