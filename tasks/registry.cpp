#include "tasks/registry.h"

#include <memory>
#include <sstream>

#include "sim/error.h"

namespace tudp::tasks {

// the factories, one per task file
std::unique_ptr<Task> make_open_drawer();
std::unique_ptr<Task> make_turn_tap();
std::unique_ptr<Task> make_push_buttons();
std::unique_ptr<Task> make_slide_block_to_color_target();
std::unique_ptr<Task> make_stack_blocks();
std::unique_ptr<Task> make_close_jar();
std::unique_ptr<Task> make_reach_and_drag();
std::unique_ptr<Task> make_sweep_to_dustpan_of_size();
std::unique_ptr<Task> make_meat_off_grill();
std::unique_ptr<Task> make_place_wine_at_rack_location();
std::unique_ptr<Task> make_put_item_in_drawer();
std::unique_ptr<Task> make_put_money_in_safe();
std::unique_ptr<Task> make_put_groceries_in_cupboard();
std::unique_ptr<Task> make_insert_onto_square_peg();
std::unique_ptr<Task> make_light_bulb_in();
std::unique_ptr<Task> make_stack_cups();
std::unique_ptr<Task> make_place_shape_in_shape_sorter();
std::unique_ptr<Task> make_place_cups();

namespace {

std::vector<std::unique_ptr<Task>> make_all() {
  std::vector<std::unique_ptr<Task>> v;
  v.push_back(make_open_drawer());
  v.push_back(make_turn_tap());
  v.push_back(make_push_buttons());
  v.push_back(make_slide_block_to_color_target());
  v.push_back(make_stack_blocks());
  v.push_back(make_close_jar());
  v.push_back(make_reach_and_drag());
  v.push_back(make_sweep_to_dustpan_of_size());
  v.push_back(make_meat_off_grill());
  v.push_back(make_place_wine_at_rack_location());
  v.push_back(make_put_item_in_drawer());
  v.push_back(make_put_money_in_safe());
  v.push_back(make_put_groceries_in_cupboard());
  v.push_back(make_insert_onto_square_peg());
  v.push_back(make_light_bulb_in());
  v.push_back(make_stack_cups());
  v.push_back(make_place_shape_in_shape_sorter());
  v.push_back(make_place_cups());
  return v;
}

}  // namespace

const std::vector<const Task*>& all_tasks() {
  static const std::vector<std::unique_ptr<Task>> owned = make_all();
  static const std::vector<const Task*> view = [] {
    std::vector<const Task*> v;
    for (const auto& t : owned) v.push_back(t.get());
    return v;
  }();
  return view;
}

const Task& find_task(const std::string& name) {
  std::string known;
  for (const Task* t : all_tasks()) {
    if (t->name() == name) return *t;
    known += (known.empty() ? "" : ", ") + t->name();
  }
  throw InputError("unknown task '" + name + "' (known: " + known + ")");
}

std::vector<const Task*> select_tasks(const std::string& list) {
  if (list == "all") return all_tasks();
  std::vector<const Task*> out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) throw InputError("empty task name in '" + list + "' (expected a,b,c or all)");
    out.push_back(&find_task(name));
  }
  if (out.empty()) throw InputError("no tasks given (expected a,b,c or all)");
  return out;
}

}  // namespace tudp::tasks
