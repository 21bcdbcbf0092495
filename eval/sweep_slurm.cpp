// Slurm: a job array per stage of a sweep and a submit script chaining them.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "eval/sweep.h"
#include "sim/error.h"
#include "sim/files.h"

namespace tudp::eval {

namespace fs = std::filesystem;

std::vector<fs::path> write_slurm(const Plan& plan, const Jobs& jobs, const fs::path& plan_file,
                                  const fs::path& out, const fs::path& binary, int gpus_per_training) {
  if (gpus_per_training < 0)
    throw InputError("--slurm-gpus " + std::to_string(gpus_per_training) + ": expected 0 or more GPUs");
  const fs::path dir = out / "slurm";
  create_output_directory(dir / "logs", "Slurm directory");
  std::vector<fs::path> files;
  const fs::path abs_out = fs::absolute(out), abs_plan = fs::absolute(plan_file),
                 abs_bin = fs::absolute(binary);
  // the three stages' arrays, then the report: one task
  std::vector<std::string> stages;
  for (Stage s : {Stage::kData, Stage::kTrain, Stage::kEval})
    if (jobs.count(s) > 0) stages.push_back(stage_name(s));
  stages.push_back("report");
  for (const std::string& name : stages) {
    const bool report = name == "report";
    const int n = report ? 1 : jobs.count(stage_from_name(name));
    const fs::path f = dir / (name + ".sbatch");
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# " << name << " stage of plan '" << plan.name << "': " << n
      << " job(s), written by tudp-bench sweep --emit-slurm\n"
      << "#SBATCH --job-name=tudp-" << slug(plan.name) << "-" << name << "\n";
    if (!report) o << "#SBATCH --array=0-" << n - 1 << "\n";
    o << "#SBATCH --cpus-per-task=" << (report ? 1 : plan.workers) << "\n";
    if (name == "train" && gpus_per_training > 0) o << "#SBATCH --gres=gpu:" << gpus_per_training << "\n";
    o << "#SBATCH --output=" << (fs::absolute(dir) / "logs" / (name + (report ? ".log" : "_%a.log"))).string()
      << "\n"
      << "set -euo pipefail\n"
      << "export OPENBLAS_NUM_THREADS=1\n"
      << "exec '" << abs_bin.string() << "' sweep '" << abs_plan.string() << "' --out '" << abs_out.string()
      << "' --stage " << name << (report ? "\n" : " --job \"${SLURM_ARRAY_TASK_ID}\"\n");
    write_file_atomic(f, o.str());
    files.push_back(f);
  }
  const fs::path submit = dir / "submit.sh";
  {
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# Submits the stages of plan '" << plan.name
      << "' as Slurm job arrays, each after the last succeeded.\n"
      << "# The last job writes the report into " << (abs_out / "report").string() << "\n"
      << "set -euo pipefail\n"
      << "cd \"$(dirname \"$0\")\"\n"
      << "after=\"\"\n";
    for (const std::string& n : stages) {
      o << n << "=$(sbatch --parsable ${after:+--dependency=afterok:${after}} " << n << ".sbatch)\n"
        << "echo \"submitted the " << n << " stage: job ${" << n << "}\"\n"
        << "after=${" << n << "}\n";
    }
    write_file_atomic(submit, o.str());
  }
  fs::permissions(submit, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  files.push_back(submit);
  return files;
}

}  // namespace tudp::eval
