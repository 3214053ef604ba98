#include "analysis/elimination.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "core/error.hpp"

namespace ft4dem::analysis {
namespace {

Eigen::MatrixXd columns(const Eigen::MatrixXd& x, const std::vector<int>& cols) {
  Eigen::MatrixXd out(x.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = x.col(cols[c]);
  return out;
}

OlsResults fit_columns(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                       const std::vector<std::string>& names, const std::vector<int>& cols) {
  std::vector<std::string> n;
  for (int c : cols) n.push_back(names[static_cast<std::size_t>(c)]);
  return OlsModel(y, columns(x, cols), n).fit();
}

/// Columns ordered by ascending norm in `fit` (ties: later term first, as the more complex).
std::vector<int> rank_by_norm(const OlsResults& fit, const std::vector<int>& cols) {
  std::vector<std::size_t> idx(cols.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    if (fit.terms[a].norm != fit.terms[b].norm) return fit.terms[a].norm < fit.terms[b].norm;
    return a > b;
  });
  std::vector<int> out;
  for (auto i : idx) out.push_back(cols[i]);
  return out;
}

}  // namespace

ReductionRule ReductionRule::parse(const std::string& text) {
  ReductionRule r;
  if (text == "default") return r;
  std::string rest = text;
  while (!rest.empty()) {
    const auto plus = rest.find('+');
    const std::string part = rest.substr(0, plus);
    rest = plus == std::string::npos ? "" : rest.substr(plus + 1);
    if (part == "rerank") {
      r.rerank_each_step = true;
    } else if (part == "first-rejection") {
      r.stop_at_first_rejection = true;
    } else if (part == "cumulative") {
      r.against_start = true;
    } else {
      throw InputError("rule '" + text +
                       "': allowed are default or '+'-joined rerank, first-rejection, cumulative");
    }
  }
  return r;
}

std::string ReductionRule::label() const {
  std::string s;
  if (rerank_each_step) s += "rerank";
  if (stop_at_first_rejection) s += std::string(s.empty() ? "" : "+") + "first-rejection";
  if (against_start) s += std::string(s.empty() ? "" : "+") + "cumulative";
  return s.empty() ? "default" : s;
}

Reduction reduce(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                 const std::vector<std::string>& names, const ReductionRule& rule) {
  Reduction red;
  red.start_terms = names;
  std::vector<int> current(names.size());
  std::iota(current.begin(), current.end(), 0);
  red.start_fit = fit_columns(x, y, names, current);
  OlsResults cur_fit = red.start_fit;
  std::vector<int> ranking = rank_by_norm(cur_fit, current);
  for (int c : ranking) red.ranking.push_back(names[static_cast<std::size_t>(c)]);
  std::vector<double> rank_norm(names.size(), 0);
  for (std::size_t i = 0; i < current.size(); ++i) rank_norm[current[i]] = cur_fit.terms[i].norm;

  const long n = static_cast<long>(y.size());
  int step = 0;
  bool accepted_any = true;
  while (accepted_any && current.size() > 1) {
    accepted_any = false;
    const long p = static_cast<long>(current.size());
    const long p_start = static_cast<long>(names.size());
    const long df1 = rule.against_start ? p_start - p + 1 : 1;
    const long df2 = rule.against_start ? n - p_start : n - p;
    const double sse_ref = rule.against_start ? red.start_fit.sse : cur_fit.sse;
    const double f_crit = f_quantile_upper(rule.alpha, static_cast<double>(df1),
                                           static_cast<double>(df2));
    for (int cand : ranking) {
      if (std::find(current.begin(), current.end(), cand) == current.end()) continue;
      std::vector<int> reduced;
      for (int c : current)
        if (c != cand) reduced.push_back(c);
      const double sse_red = residual_sum_of_squares(columns(x, reduced), y);
      EliminationStep s;
      s.step = ++step;
      s.term = names[static_cast<std::size_t>(cand)];
      s.norm = rank_norm[static_cast<std::size_t>(cand)];
      s.p_before = p;
      s.f_crit = f_crit;
      s.df1 = df1;
      s.df2 = df2;
      s.partial_f = sse_ref > 0
                        ? ((sse_red - sse_ref) / static_cast<double>(df1)) /
                              (sse_ref / static_cast<double>(df2))
                        : (sse_red > 0 ? std::numeric_limits<double>::infinity() : 0);
      s.accepted = s.partial_f < f_crit;
      red.steps.push_back(s);
      if (s.accepted) {
        current = reduced;
        cur_fit = fit_columns(x, y, names, current);
        if (rule.rerank_each_step) {
          ranking = rank_by_norm(cur_fit, current);
          for (std::size_t i = 0; i < current.size(); ++i)
            rank_norm[current[i]] = cur_fit.terms[i].norm;
        }
        accepted_any = true;
        break;
      }
      if (rule.stop_at_first_rejection) break;
    }
  }
  red.final_columns = current;
  red.final_fit = cur_fit;
  return red;
}

}  // namespace ft4dem::analysis
