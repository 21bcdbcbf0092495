// An evaluation run's episodes.jsonl (eval::read_records: report, compare, dashboard, eval's resume):
// every line a record or a named problem, never a crash
#include "eval/records.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = tudp::fuzz::scratch_dir("records") / "episodes.jsonl";
  tudp::fuzz::write_file(file, tudp::fuzz::text_of(data, size));
  tudp::fuzz::returns_or_refuses([&] {
    const tudp::eval::RecordFile r = tudp::eval::read_records(file);
    for (const auto& record : r.records) (void)tudp::eval::record_key(record);
  });
  return 0;
}
