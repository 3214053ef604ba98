// ft4dem report: Table 3, a tiny real study and one of its runs rendered and checked in headless
// Chromium (every <svg> laid out with a non-zero size, no console messages), and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "report/html.hpp"
#include "report/report.hpp"
#include "../common/tmp_dir.hpp"

namespace fs = std::filesystem;
using namespace ft4dem::report;

namespace {

const char* CHROMIUM = "/usr/bin/chromium";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(ft4test::tmp_dir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

bool gnuplot_available() { return sh("gnuplot -e exit >/dev/null 2>&1") == 0; }

const std::string CHROMIUM_FLAGS =
    " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
    " --disable-component-update --disable-sync --enable-logging=stderr --v=0";

/// What the browser saw: the size of every <svg> and the console lines.
struct BrowserCheck {
  int svgs = -1;
  int empty_svgs = 0;
  std::vector<std::string> sizes;
  std::vector<std::string> console;
  bool screenshot = false;
};

/// Opens a copy of `html` with a test-only script that measures every <svg> and writes the
/// result into the DOM; reads it back with --dump-dom, collects "CONSOLE" lines from the log,
/// and keeps a 1280x4000 screenshot as a test artefact (<name>.png in build/tests/report,
/// where it outlives the test process's scratch folder).
BrowserCheck check_in_chromium(const fs::path& html, const std::string& name) {
  BrowserCheck c;
  const fs::path dir = fs::path(ft4test::tmp_dir()) / ("chromium-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string page = read(html);
  const std::string probe =
      "<script>(function(){var out=[];document.querySelectorAll('svg').forEach(function(s){"
      "var r=s.getBoundingClientRect();out.push(Math.round(r.width)+'x'+Math.round(r.height));});"
      "var p=document.createElement('pre');p.id='ft4dem-test-probe';"
      "p.textContent='SVGS '+out.length+' '+out.join(' ')+' END';document.body.appendChild(p);})();</script>\n";
  const auto end = page.rfind("</body>");
  page.insert(end == std::string::npos ? page.size() : end, probe);
  const fs::path copy = html.parent_path() / (html.stem().string() + ".test-probe.html");
  write(copy, page);
  const std::string base = "timeout 180 " + std::string(CHROMIUM) + CHROMIUM_FLAGS;
  sh(base + " --user-data-dir=" + (dir / "profile1").string() + " --virtual-time-budget=5000 --dump-dom file://" +
     copy.string() + " >" + (dir / "dom.html").string() + " 2>" + (dir / "log1.txt").string());
  const fs::path png = fs::path(TEST_TMP_BASE) / (name + ".png");  // kept after the run
  fs::remove(png);
  sh(base + " --user-data-dir=" + (dir / "profile2").string() + " --screenshot=" + png.string() +
     " --window-size=1280,4000 file://" + html.string() + " >/dev/null 2>" + (dir / "log2.txt").string());
  c.screenshot = fs::exists(png) && fs::file_size(png) > 10000;
  const std::string dom = read(dir / "dom.html");
  const std::regex re("SVGS (\\d+) ([0-9x ]*)END");
  std::smatch m;
  if (std::regex_search(dom, m, re)) {
    c.svgs = std::stoi(m[1]);
    std::istringstream sizes(m[2].str());
    for (std::string s; sizes >> s;) {
      c.sizes.push_back(s);
      const auto x = s.find('x');
      if (std::stoi(s.substr(0, x)) <= 0 || std::stoi(s.substr(x + 1)) <= 0) ++c.empty_svgs;
    }
  }
  for (const char* log : {"log1.txt", "log2.txt"}) {
    std::istringstream in(read(dir / log));
    for (std::string line; std::getline(in, line);)
      if (line.find("CONSOLE") != std::string::npos) c.console.push_back(line);
  }
  return c;
}

void expect_browser_ok(const fs::path& html, const std::string& name, int min_svgs) {
  if (!fs::exists(CHROMIUM)) GTEST_SKIP() << CHROMIUM << " not installed (scripts/setup installs it)";
  const BrowserCheck c = check_in_chromium(html, name);
  EXPECT_GE(c.svgs, min_svgs) << "figures the browser found in " << html;
  EXPECT_EQ(c.empty_svgs, 0) << "figures laid out with zero width or height";
  for (const auto& l : c.console) ADD_FAILURE() << "console: " << l;
  EXPECT_TRUE(c.screenshot) << "no screenshot " << name << ".png";
}

/// The default run made tiny: 400 spheres of 6 mm, no split, fast short strokes (seconds; at a
/// tip speed of 0.5-1 m/s and Y = 2e7 Pa the spheres overlap by more than the 20% limit).
std::string tiny_base() {
  std::string t = read(fs::path(SOURCE_DIR) / "examples" / "ft4_default.toml");
  auto rep = [&](const std::string& a, const std::string& b) {
    const auto p = t.find(a);
    EXPECT_NE(p, std::string::npos) << a;
    if (p != std::string::npos) t.replace(p, a.size(), b);
  };
  rep("count = 1700", "count = 400");
  rep("diameter = 0.004 ", "diameter = 0.006 ");
  rep("split = true", "split = false");
  rep("settle_time_max = 1.5", "settle_time_max = 0.5");
  rep("youngs_modulus = 2.0e7", "youngs_modulus = 1.0e8");  // the particles' (first) entry
  rep("tip_speed = 0.1 ", "tip_speed = 0.3 ");
  rep("stroke_duration = 4.5", "stroke_duration = 0.5");
  rep("vtk_interval = 0.25", "vtk_interval = 0.3");
  return t;
}

/// A 2^2 + 1 centre study on mu_s and mu_r of the tiny bed, run for real once per build of ft4dem.
/// CTest runs the tests that use it in parallel processes: each process runs the study in a
/// folder of its own, the first to finish renames it into place and later ones reuse it.
const fs::path& tiny_study() {
  static fs::path out;
  if (!out.empty()) return out;
  const fs::path shared = ft4test::shared_dir("tiny-study", FT4DEM_EXE);
  if (fs::exists(shared / "done")) return out = shared / "out";
  const fs::path d = fresh("tiny-study." + std::to_string(::getpid()));
  write(d / "base.toml", tiny_base());
  write(d / "study.toml",
        "description = \"tiny test study: 2^2 + 1 centre point on a 400-sphere bed\"\n"
        "base = \"base.toml\"\n[design]\ntype = \"full\"\ncenter_points = 1\nseed = 1\n"
        "[[factors]]\nname = \"mu_s\"\nkey = \"interactions[0].friction\"\nlow = 0.05\nhigh = 0.5\n"
        "scale = \"linear\"\nunit = \"-\"\n"
        "[[factors]]\nname = \"mu_r\"\nkey = \"interactions[0].rolling_friction\"\nlow = 0.05\nhigh = 0.45\n"
        "scale = \"linear\"\nunit = \"-\"\n");
  const int rc = sh(std::string(FT4DEM_EXE) + " study " + (d / "study.toml").string() + " --out " +
                    (d / "out").string() + " --jobs 2 --quiet > " + (d / "study.log").string() + " 2>&1");
  EXPECT_EQ(rc, 0) << read(d / "study.log");
  if (rc != 0) return out = d / "out";
  write(d / "done", "");
  std::error_code ec;
  fs::rename(d, shared, ec);  // fails harmlessly when another process got there first
  return out = (ec ? d : shared) / "out";
}

}  // namespace

TEST(ReportTable, Table3HasModelsFiguresAndFindingsAndRendersInChromium) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path out = fresh("table3");
  ReportOptions o;
  o.out_dir = out.string();
  const ReportOutcome r = make_report(std::string(SOURCE_DIR) + "/examples/wilkinson2017", o);
  EXPECT_EQ(r.kind, FolderKind::table);
  EXPECT_EQ(r.completeness, Completeness::complete);
  EXPECT_TRUE(r.problems.empty());
  // 5 effect plots, 2 norm charts, 2 parity plots, 3 designs x 2 responses biplots.
  EXPECT_EQ(r.figures, 15);
  EXPECT_EQ(r.figures_failed, 0);
  const std::string html = read(r.path);
  EXPECT_EQ(count(html, "<svg"), 15);
  // The models of the analysis issue (docs/analysis.md): BFE half mu_s 0.88 ± 0.35, quarter
  // intercept -0.36 ± 0.26; SE quarter mu_s 0.15 ± 0.05.
  EXPECT_NE(html.find("0.88 ± 0.35"), std::string::npos);
  EXPECT_NE(html.find("-0.36 ± 0.26"), std::string::npos);
  EXPECT_NE(html.find("0.15 ± 0.05"), std::string::npos);
  EXPECT_NE(html.find("<details><summary>BFE, full: final model"), std::string::npos);
  EXPECT_NE(html.find("Which parameters drive BFE and SE"), std::string::npos);
  EXPECT_NE(html.find("Aliasing in quarter"), std::string::npos);
  EXPECT_NE(html.find("not unique"), std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);
  // Self-contained: nothing fetched from anywhere (the SVG namespaces are names, not fetches).
  for (const char* fetch : {" src=", "href=\"http", "href='http", "url(http", "@import", "<link"})
    EXPECT_EQ(html.find(fetch), std::string::npos) << fetch;
  expect_browser_ok(r.path, "report_table3", 15);
}

TEST(ReportStudy, TinyRealStudyHasEveryPartAndRendersInChromium) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path& study = tiny_study();
  ReportOptions o;
  o.out_dir = (fs::path(ft4test::tmp_dir()) / "tiny-study-report").string();
  const ReportOutcome r = make_report(study.string(), o);
  EXPECT_EQ(r.kind, FolderKind::study);
  EXPECT_EQ(r.completeness, Completeness::complete);
  for (const auto& p : r.problems) ADD_FAILURE() << p;
  const std::string html = read(r.path);
  // Fig. 3 + 2 effect plots + 2 norm charts + 2 parity + 2 biplots.
  EXPECT_EQ(r.figures, 9);
  EXPECT_EQ(r.figures_failed, 0);
  for (const char* part : {"What was run", "Results (Table 3)", "Fitted models (Tables 4-5)", "elimination path",
                           "Figures", "Force, torque and energy against time", "Which parameters drive BFE and SE",
                           "particles", "time step", "wall time", "Fixed parameters"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  // The order the issue asks for.
  EXPECT_LT(html.find("id=\"what\""), html.find("id=\"results\""));
  EXPECT_LT(html.find("id=\"results\""), html.find("id=\"models\""));
  EXPECT_LT(html.find("id=\"models\""), html.find("id=\"figures\""));
  EXPECT_LT(html.find("id=\"figures\""), html.find("id=\"findings\""));
  expect_browser_ok(r.path, "report_tiny_study", 9);
}

TEST(ReportRun, SingleRunHasSummaryTracesAndBed) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path run = tiny_study() / "points" / "001";
  ReportOptions o;
  o.out_dir = (fs::path(ft4test::tmp_dir()) / "tiny-run-report").string();
  const ReportOutcome r = make_report(run.string(), o);
  EXPECT_EQ(r.kind, FolderKind::run);
  EXPECT_EQ(r.completeness, Completeness::complete);
  EXPECT_EQ(r.figures, 2);  // traces, bed
  const std::string html = read(r.path);
  EXPECT_NE(html.find("BFE_J"), std::string::npos);
  EXPECT_NE(html.find("The bed"), std::string::npos);
  expect_browser_ok(r.path, "report_tiny_run", 2);
}

TEST(ReportBadInput, NotAFolderOfAnyKindIsAClearError) {
  const fs::path d = fresh("not-a-study");
  write(d / "notes.txt", "hello\n");
  try {
    make_report(d.string());
    FAIL() << "expected InputError";
  } catch (const ft4dem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not a study folder (no design.csv)"), std::string::npos) << m;
    EXPECT_NE(m.find("results table"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(d / "report.html"));
  EXPECT_THROW(make_report((d / "missing").string()), ft4dem::InputError);
}

TEST(ReportBadInput, StudyWithEveryPointFailedGivesAPartialReportWithTheErrors) {
  if (std::string(FAKE_RUNNER).empty()) GTEST_SKIP() << "fake_runner (tests/doe) not built";
  const fs::path d = fresh("all-failed");
  write(d / "base.toml", tiny_base());
  write(d / "study.toml",
        "base = \"base.toml\"\n[design]\ntype = \"full\"\n"
        "[[factors]]\nname = \"mu_s\"\nkey = \"interactions[0].friction\"\nlow = 0.05\nhigh = 0.5\n"
        "[[factors]]\nname = \"mu_r\"\nkey = \"interactions[0].rolling_friction\"\nlow = 0.05\nhigh = 0.45\n");
  sh("FT4DEM_STUDY_RUNNER=" + std::string(FAKE_RUNNER) + " FAKE_FAIL=001,002,003,004 " + FT4DEM_EXE + " study " +
     (d / "study.toml").string() + " --out " + (d / "out").string() + " --quiet >/dev/null 2>&1");
  const ReportOutcome r = make_report((d / "out").string());
  EXPECT_EQ(r.completeness, Completeness::all_failed);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_NE(r.problems.front().find("every point of the study failed"), std::string::npos) << r.problems.front();
  const std::string html = read(r.path);
  EXPECT_NE(html.find("This report is partial"), std::string::npos);
  EXPECT_NE(html.find("class=\"failed\""), std::string::npos);
  EXPECT_NE(html.find("particle 7 left the vessel"), std::string::npos);  // the error, in the table
  // The CLI: exit code 3 and the message.
  const int rc = sh(std::string(FT4DEM_EXE) + " report " + (d / "out").string() + " > " + (d / "cli.log").string() + " 2>&1");
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  EXPECT_NE(read(d / "cli.log").find("every point of the study failed"), std::string::npos);
}

TEST(ReportBadInput, StudyStillRunningGivesAPartialReportOfTheFinishedPoints) {
  const fs::path& study = tiny_study();
  const fs::path d = fresh("running") / "out";
  fs::copy(study, d, fs::copy_options::recursive);
  // Point 3 "in progress": its summary gone, a checkpoint present, pending in results.csv.
  fs::remove(d / "points" / "003" / "summary.json");
  write(d / "points" / "003" / "checkpoint.bin", "x");
  std::string results = read(d / "results.csv");
  results = std::regex_replace(results, std::regex("\n3,([^\n]*),ok,"), "\n3,$1,pending,");
  write(d / "results.csv", results);
  const ReportOutcome r = make_report(d.string());
  EXPECT_EQ(r.completeness, Completeness::running);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_NE(r.problems.front().find("still running or was cut off"), std::string::npos) << r.problems.front();
  EXPECT_NE(r.problems.front().find("checkpoint.bin"), std::string::npos) << r.problems.front();
  const std::string html = read(r.path);
  EXPECT_NE(html.find("This report is partial"), std::string::npos);
  EXPECT_NE(html.find("class=\"pending\""), std::string::npos);
  const int rc = sh(std::string(FT4DEM_EXE) + " report " + d.string() + " >/dev/null 2>&1");
  EXPECT_EQ(WEXITSTATUS(rc), 4);
}

TEST(ReportBrowser, TheChromiumCheckSeesConsoleErrorsAndEmptyFigures) {
  if (!fs::exists(CHROMIUM)) GTEST_SKIP() << CHROMIUM << " not installed";
  const fs::path d = fresh("browser-self-test");
  write(d / "bad.html",
        "<!DOCTYPE html><html><body><svg width=\"0\" height=\"0\"></svg>"
        "<script>console.error('deliberate'); undefined_function();</script></body></html>");
  const BrowserCheck c = check_in_chromium(d / "bad.html", "browser_self_test");
  EXPECT_EQ(c.svgs, 1);
  EXPECT_EQ(c.empty_svgs, 1);
  EXPECT_GE(c.console.size(), 1u);
}

TEST(ReportHtml, TermNamesAndEscaping) {
  EXPECT_EQ(term_html("mu_s*mu_r"), "μ<sub>s</sub>·μ<sub>r</sub>");
  EXPECT_EQ(term_html("Y^2"), "Y<sup>2</sup>");
  EXPECT_EQ(term_gnuplot("e_p*k"), "e_{p}·k");
  EXPECT_EQ(escape("<a href='x'>&"), "&lt;a href=&#39;x&#39;&gt;&amp;");
}
