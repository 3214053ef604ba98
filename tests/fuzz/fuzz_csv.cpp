// Fuzz target: results tables (CSV) as `ft4dem analyze` and `ft4dem report` read them
// (CsvTable::parse, then the whole analysis of the designs the table names), and a study's
// design.csv (doe::read_design_csv).
#include <cstdint>

#include "analysis/analyze.hpp"
#include "analysis/csv_table.hpp"
#include "doe/study.hpp"
#include "fuzz_common.hpp"

using namespace ft4dem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::only_input_errors("CsvTable + analyze", [&] {
    const analysis::CsvTable t = analysis::CsvTable::parse(text, "results.csv");
    for (std::size_t r = 0; r < t.rows(); ++r)
      for (std::size_t c = 0; c < t.header().size(); ++c) {
        try {
          t.number(r, c);
        } catch (const InputError&) {
        }
      }
    analysis::AnalyzeOptions o;
    o.designs = analysis::design_names(t, o);
    analysis::analyze(t, o);
  });
  const std::string path = fuzz::write_input("design.csv", data, size);
  fuzz::only_input_errors("read_design_csv", [&] { doe::read_design_csv(path); });
  return 0;
}
