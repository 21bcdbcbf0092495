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
                                  const fs::path& out, const fs::path& binary) {
  const fs::path dir = out / "slurm";
  create_output_directory(dir / "logs", "Slurm directory");
  std::vector<fs::path> files;
  const fs::path abs_out = fs::absolute(out), abs_plan = fs::absolute(plan_file),
                 abs_bin = fs::absolute(binary);
  for (Stage s : {Stage::kData, Stage::kTrain, Stage::kEval}) {
    const int n = jobs.count(s);
    if (n == 0) continue;
    const fs::path f = dir / (std::string(stage_name(s)) + ".sbatch");
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# " << stage_name(s) << " stage of plan '" << plan.name << "': " << n
      << " job(s), written by tudp-bench sweep --emit-slurm\n"
      << "#SBATCH --job-name=tudp-" << slug(plan.name) << "-" << stage_name(s) << "\n"
      << "#SBATCH --array=0-" << n - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << plan.workers << "\n"
      << (s == Stage::kTrain ? "#SBATCH --gres=gpu:1\n" : "") << "#SBATCH --output="
      << (fs::absolute(dir) / "logs" / (std::string(stage_name(s)) + "_%a.log")).string() << "\n"
      << "set -euo pipefail\n"
      << "export OPENBLAS_NUM_THREADS=1\n"
      << "exec '" << abs_bin.string() << "' sweep '" << abs_plan.string() << "' --out '" << abs_out.string()
      << "' --stage " << stage_name(s) << " --job \"${SLURM_ARRAY_TASK_ID}\"\n";
    write_file_atomic(f, o.str());
    files.push_back(f);
  }
  const fs::path submit = dir / "submit.sh";
  {
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# Submits the stages of plan '" << plan.name
      << "' as Slurm job arrays, each after the last succeeded.\n"
      << "# Afterwards: tudp-bench report " << (abs_out / "eval").string() << "/* --out "
      << (abs_out / "report").string() << "\n"
      << "set -euo pipefail\n"
      << "cd \"$(dirname \"$0\")\"\n"
      << "after=\"\"\n";
    for (Stage st : {Stage::kData, Stage::kTrain, Stage::kEval}) {
      if (jobs.count(st) == 0) continue;
      const std::string n = stage_name(st);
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
