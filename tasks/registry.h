// The one explicit list of tasks (self-registering statics get dropped by the linker from static
// libraries). Adding a task: write tasks/<name>.cpp with a make_<name>() factory and add one line to
// registry.cpp.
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
