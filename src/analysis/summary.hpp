#pragma once
/// Format-neutral summary tables of an analysis (statsmodels' Summary): the text and CSV
/// renderers print them; the report may render the same tables as HTML.
#include <string>
#include <vector>

#include "analysis/analyze.hpp"

namespace ft4dem::analysis {

struct SummaryTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> notes;
};

/// "estimate ± ci" in the paper's style: two decimals when 0.1 <= |estimate| < 10
/// ("2.32 ± 0.33"), otherwise one decimal times a power of ten ("9.3 ± 5.3 ×10^-3").
std::string paper_style(double estimate, double ci95);

/// One table per response laid out like the paper's Tables 4 and 5: final terms (rows, Eq. 14
/// order) by design (columns), then R², F, n and p.
std::vector<SummaryTable> paper_tables(const AnalysisResults& results);
/// Every statistic of one final model.
SummaryTable model_table(const DesignAnalysis& design, const ResponseAnalysis& response);
/// The elimination path: every tried removal.
SummaryTable elimination_table(const DesignAnalysis& design, const ResponseAnalysis& response);
/// Eigenvalues, explained variance and loadings (non-unique components marked).
SummaryTable pca_table(const DesignAnalysis& design, const ResponseAnalysis& response);

std::string render_text(const SummaryTable& table);
std::string render_csv(const SummaryTable& table);

/// Writes DIR/analysis.json, DIR/tables.txt and the CSV tables (models.csv, terms.csv,
/// elimination.csv, fits.csv, pca_loadings.csv, pca_scores.csv, paper_table_<response>.csv
/// in the layout of Tables 4-5); creates DIR.
void write_outputs(const AnalysisResults& results, const std::string& dir);
/// Everything render_text prints for the whole analysis (what `ft4dem analyze` shows).
std::string render_all_text(const AnalysisResults& results);

}  // namespace ft4dem::analysis
