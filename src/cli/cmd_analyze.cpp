// `ft4dem analyze`: effects-and-interactions regression with sensitivity-ranked elimination,
// F-tests and PCA on a results table (Wilkinson et al. 2017, §2.3 and §4). Thin: parses the
// options, calls ft4dem::analysis, prints the tables and writes DIR/analysis.json and CSVs.
#include <iostream>
#include <sstream>

#include "analysis/analyze.hpp"
#include "analysis/summary.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"

namespace ft4dem::cli {
namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::pair<std::string, std::string> key_value(const std::string& s, const std::string& option) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
    throw InputError(option + " '" + s + "': expected NAME=VALUE");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

struct Args {
  std::string input;
  std::string out;
  std::string design = "all";
  std::string response = "BFE,SE";
  std::string encoding = "paper";
  std::string rule = "default";
  std::string factors;
  std::string log10;
  std::string terms;
  std::vector<std::string> columns;
  std::vector<std::string> rows;
  bool quadratic = false;
  bool no_pca = false;
  bool quiet = false;
};

void run(const Args& a) {
  using namespace ft4dem::analysis;
  AnalyzeOptions o;
  o.encoding = a.encoding;
  o.factors = paper_factors(a.encoding);  // validates the encoding name
  o.rule = ReductionRule::parse(a.rule);
  o.quadratic = a.quadratic;
  o.pca = !a.no_pca;
  if (!a.factors.empty()) {
    std::vector<FactorEncoding> chosen;
    for (const auto& name : split_list(a.factors)) {
      bool found = false;
      for (const auto& f : o.factors)
        if (f.name == name) {
          chosen.push_back(f);
          found = true;
        }
      if (!found) chosen.push_back({name, name, "1", false, a.encoding == "coded", 0, 0});
    }
    o.factors = chosen;
  }
  for (const auto& name : split_list(a.log10)) {
    bool found = false;
    for (auto& f : o.factors)
      if (f.name == name) f.log10 = found = true;
    if (!found) throw InputError("--log10 " + name + ": not one of the factors");
  }
  o.responses = split_list(a.response);
  o.terms = split_list(a.terms);
  for (const auto& c : a.columns) {
    const auto [name, column] = key_value(c, "--column");
    bool used = false;
    for (auto& f : o.factors)
      if (f.name == name) f.column = column, used = true;
    for (const auto& r : o.responses)
      if (r == name) o.response_columns[r] = column, used = true;
    if (name == "point") o.point_column = column, used = true;
    if (name == "status") o.status_column = column, used = true;
    if (name == "designs") o.design_column = column, used = true;
    if (!used)
      throw InputError("--column " + c + ": '" + name +
                       "' is not a factor, a response, point, status or designs");
  }
  for (const auto& r : a.rows) {
    const auto [name, list] = key_value(r, "--rows");
    std::vector<long> rows;
    for (const auto& item : split_list(list)) {
      try {
        std::size_t used = 0;
        const long v = std::stol(item, &used);
        if (used != item.size()) throw std::invalid_argument(item);
        rows.push_back(v);
      } catch (const std::exception&) {
        throw InputError("--rows " + r + ": '" + item + "' is not a row number");
      }
    }
    o.design_rows[name] = rows;
  }
  const CsvTable table = CsvTable::read(a.input);
  const auto available = design_names(table, o);
  if (a.design == "all") {
    o.designs = available;
  } else {
    o.designs = split_list(a.design);
    for (const auto& d : o.designs)
      if (std::find(available.begin(), available.end(), d) == available.end()) {
        std::string list;
        for (const auto& x : available) list += (list.empty() ? "" : ", ") + x;
        throw InputError("--design " + d + ": not in " + a.input + " (designs there: " + list +
                         "; name runs with a 'designs' column or --rows " + d + "=1,2,...)");
      }
  }
  const AnalysisResults res = analyze(table, o);
  write_outputs(res, a.out);
  if (!a.quiet) std::cout << render_all_text(res);
  std::cout << "wrote " << a.out << "/analysis.json, tables.txt and CSV tables\n";
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "analyze",
      "Effects-and-interactions regression (Eq. 14) with Jacobian-ranked elimination and F-tests "
      "(Eqs 8-9), 95% CIs, R², overall F, and PCA (Eq. 10) of a results table");
  cmd->add_option("results", args->input, "results table (CSV; e.g. a study's results.csv)")
      ->required();
  cmd->add_option("--out", args->out, "output folder for analysis.json and CSV tables")->required();
  cmd->add_option("--design", args->design,
                  "designs to analyse, comma-separated (full, half, quarter, ... or all)")
      ->capture_default_str();
  cmd->add_option("--response", args->response, "response columns, comma-separated")
      ->capture_default_str();
  cmd->add_option("--encoding", args->encoding,
                  "factor encoding: paper (mu natural, Y and k log10), coded (-1..+1), natural")
      ->check(CLI::IsMember({"paper", "coded", "natural"}))
      ->capture_default_str();
  cmd->add_option("--rule", args->rule,
                  "reduction rule: default (rank once, try next on rejection), rerank, "
                  "first-rejection, cumulative (test against the starting model), or options "
                  "joined by '+'")
      ->capture_default_str();
  cmd->add_flag("--quadratic", args->quadratic, "add quadratic terms to the starting model");
  cmd->add_option("--factors", args->factors,
                  "factor columns, comma-separated (default mu_s,mu_r,e_p,Y,k)");
  cmd->add_option("--log10", args->log10, "extra factors to enter as log10, comma-separated");
  cmd->add_option("--column", args->columns,
                  "map a factor, response, point, status or designs to another column: NAME=COLUMN");
  cmd->add_option("--rows", args->rows,
                  "define a design by 1-based data row numbers: NAME=1,2,5,...");
  cmd->add_option("--terms", args->terms,
                  "fit exactly these terms, no reduction (e.g. mu_s,Y,k,mu_s*mu_r,Y*k)");
  cmd->add_flag("--no-pca", args->no_pca, "skip the PCA");
  cmd->add_flag("--quiet", args->quiet, "do not print the tables");
  cmd->callback([args] { run(*args); });
}

}  // namespace ft4dem::cli
