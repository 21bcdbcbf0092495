// The samples a checkpoint reads, for the commands that feed it a dataset (probe, field).
#include "eval/observations.h"
#include "policy/config.h"
#include "policy/probe.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {

eval::SampleOptions checkpoint_samples(const std::string& checkpoint, const std::string& tasks) {
  const policy::PolicyConfig c =
      policy::config_from_json(policy::read_checkpoint_config(checkpoint), checkpoint);
  std::vector<std::string> names;
  if (!tasks.empty() && tasks != "all")
    for (const tasks::Task* t : tasks::select_tasks(tasks)) names.push_back(t->name());
  return eval::sample_options(c.model, names);
}

}  // namespace tudp::tools
