// The one explicit list of tasks (self-registering statics get dropped by the linker from static
// libraries). Adding a task: write tasks/<name>.cpp with a make_<name>() factory, add the file to
// tasks/CMakeLists.txt, and declare and push the factory in registry.cpp (two lines); the task tests
// (tests/tasks) then run every variation of it. The fidelity test (tests/tasks/fidelity_test.cpp)
// holds the 18 tasks of PerAct and their variation counts, so a task beyond them is added there too.
#pragma once

#include <string>
#include <vector>

#include "tasks/task.h"

namespace tudp::tasks {

// every registered task, in the registry's order
const std::vector<const Task*>& all_tasks();
// throws InputError naming the unknown task and listing the known ones
const Task& find_task(const std::string& name);
// "a,b,c" or "all"; throws InputError on an unknown or empty name
std::vector<const Task*> select_tasks(const std::string& list);

}  // namespace tudp::tasks
