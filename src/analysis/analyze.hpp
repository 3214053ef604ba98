#pragma once
/// The whole §4 analysis of a results table: for each design (subset of runs) and response, the
/// Eq. 14 effects-and-interactions model, its sensitivity-ranked reduction and a PCA.
/// ft4dem::analysis::analyze() is what `ft4dem analyze` runs and what the report calls in-process.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/csv_table.hpp"
#include "analysis/elimination.hpp"
#include "analysis/model_terms.hpp"
#include "analysis/pca.hpp"

namespace ft4dem::analysis {

/// Version of the analysis.json layout (docs/analysis.md); bumped on any incompatible change.
inline constexpr int ANALYSIS_SCHEMA_VERSION = 1;

struct AnalyzeOptions {
  std::string encoding = "paper";                         ///< paper | coded | natural
  std::vector<FactorEncoding> factors = paper_factors("paper");
  std::vector<std::string> responses = {"BFE", "SE"};
  std::map<std::string, std::string> response_columns;    ///< response -> column (default: same)
  std::map<std::string, std::string> response_units = {{"BFE", "J"}, {"SE", "J"}};
  /// Designs to analyse. "full" is every usable run unless design_rows names it; any other
  /// name selects the runs whose design_column lists it (';'-separated), or design_rows.
  std::vector<std::string> designs = {"full"};
  std::map<std::string, std::vector<long>> design_rows;  ///< name -> 1-based data row numbers
  std::string design_column = "designs";
  std::string status_column = "status";                   ///< rows whose status is not "ok" are skipped
  std::string point_column = "point";
  ReductionRule rule;
  bool quadratic = false;
  bool pca = true;
  /// When not empty: fit exactly these terms ("intercept", "mu_s", "mu_s*mu_r", "Y^2"), no
  /// reduction (to check a published model against the data).
  std::vector<std::string> terms;
};

/// The analysis of one response on one design.
struct ResponseAnalysis {
  std::string name;
  std::string column;
  std::string unit;
  std::string start_level;  ///< "eq14+quadratic", "eq14", "main-effects", "fixed"
  Reduction reduction;      ///< start model, path, final model
  std::vector<double> observed;
  std::vector<std::string> notes;
  PcaResults pca;
  bool has_pca = false;
  const OlsResults& final_fit() const { return reduction.final_fit; }
};

struct DesignAnalysis {
  std::string name;
  std::vector<long> rows;            ///< 1-based data rows of the table used
  std::vector<std::string> points;   ///< their point ids (row number when no id column)
  std::vector<std::string> notes;
  std::vector<ResponseAnalysis> responses;
  const ResponseAnalysis* response(const std::string& name) const;
};

struct AnalysisResults {
  std::string source;
  std::string encoding;
  std::vector<FactorEncoding> factors;
  ReductionRule rule;
  bool quadratic = false;
  std::vector<std::string> notes;  ///< table-wide (skipped rows...)
  std::vector<DesignAnalysis> designs;
  const DesignAnalysis* design(const std::string& name) const;
};

/// Parses term names against the factor names; InputError for an unknown one.
std::vector<Term> parse_terms(const std::vector<std::string>& names,
                              const std::vector<std::string>& factor_names);

/// The names listed in the design column of `table`, plus "full", in first-seen order.
std::vector<std::string> design_names(const CsvTable& table, const AnalyzeOptions& options);

/// Runs everything; InputError for bad input (missing columns, bad cells, too few runs...).
AnalysisResults analyze(const CsvTable& table, const AnalyzeOptions& options);

/// The analysis.json document (schema in docs/analysis.md).
nlohmann::ordered_json to_json(const AnalysisResults& results);

}  // namespace ft4dem::analysis
