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
#include <nlohmann/json.hpp>

#include "report/html.hpp"
#include "report/report.hpp"
#include "../common/tmp_dir.hpp"
#include "../calibrate/stand_in.hpp"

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

TEST(ReportRun, SingleRunHasSummaryTracesEnergyGradientAndBed) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path run = tiny_study() / "points" / "001";
  ReportOptions o;
  o.out_dir = (fs::path(ft4test::tmp_dir()) / "tiny-run-report").string();
  const ReportOutcome r = make_report(run.string(), o);
  EXPECT_EQ(r.kind, FolderKind::run);
  EXPECT_EQ(r.completeness, Completeness::complete);
  EXPECT_EQ(r.figures, 3);  // traces, energy gradient, bed
  const std::string html = read(r.path);
  EXPECT_NE(html.find("BFE_J"), std::string::npos);
  EXPECT_NE(html.find("Energy gradient"), std::string::npos);
  EXPECT_NE(html.find("The bed"), std::string::npos);
  expect_browser_ok(r.path, "report_tiny_run", 3);
}

// A run folder with the compressibility test's and the shear cell's summaries (summary.json
// "compressibility" and "shear_cell", piston rows in trace.csv): the report gains their tables,
// the compressibility curve and the yield locus; the piston's rows stay out of the blade trace.
TEST(ReportRun, CompressibilityAndShearCellRunHasTheirTablesAndCurves) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path run = fresh("cps-run");
  fs::copy(tiny_study() / "points" / "001", run, fs::copy_options::recursive);
  nlohmann::json s = nlohmann::json::parse(read(run / "summary.json"));
  nlohmann::json c = {{"method", "compressibility"}, {"reference_height_m", 0.025},
                      {"surface_height_m", 0.0262}, {"points", nlohmann::json::array()}};
  for (double set : {1000.0, 2000.0, 4000.0})
    c["points"].push_back({{"set_stress_Pa", set}, {"normal_stress_Pa", 0.999 * set},
                           {"overshoot_percent", 0.0}, {"height_m", 0.026 - 1e-7 * set},
                           {"compressibility_percent", -4.0 + 1e-3 * set},
                           {"compressibility_from_surface_percent", 0.7 + 1e-3 * set},
                           {"hold_time_s", 0.3}, {"converged", set > 1000.0},
                           {"mean_overlap_per_diameter", 1e-6 * set}});
  s["compressibility"] = c;
  s["shear_cell"] = {{"method", "shear_cell"},
                     {"points", {{{"name", "preshear_1"}, {"kind", "preshear"}, {"normal_stress_Pa", 9000.0},
                                  {"shear_stress_Pa", 5000.0}, {"rotation_rad", 0.4}},
                                 {{"name", "shear_3000Pa"}, {"kind", "shear"}, {"normal_stress_Pa", 3000.0},
                                  {"shear_stress_Pa", 2100.0}, {"failed", true}},
                                 {{"name", "shear_5000Pa"}, {"kind", "shear"}, {"normal_stress_Pa", 5000.0},
                                  {"shear_stress_Pa", 3200.0}, {"failed", true}}}},
                     {"yield_locus", {{"cohesion_Pa", 450.0}, {"slope", 0.55}, {"FFC", 4.2}}}};
  write(run / "summary.json", s.dump(2));
  {
    std::ofstream t(run / "trace.csv", std::ios::app);
    t << "9.0,piston_1000Pa,0.026,1.96,0.0,0.0001\n";
  }
  ReportOptions o;
  o.out_dir = (fs::path(ft4test::tmp_dir()) / "cps-run-report").string();
  const ReportOutcome r = make_report(run.string(), o);
  EXPECT_EQ(r.completeness, Completeness::complete);
  EXPECT_EQ(r.figures, 5);  // traces, energy gradient, compressibility, yield locus, bed
  const std::string html = read(r.path);
  EXPECT_NE(html.find("id=\"compressibility\""), std::string::npos);
  EXPECT_NE(html.find("no (still creeping)"), std::string::npos);
  EXPECT_NE(html.find("Compressibility against normal stress"), std::string::npos);
  EXPECT_NE(html.find("Shear cell</h2>"), std::string::npos);
  EXPECT_NE(html.find("Yield locus and Mohr circles"), std::string::npos);
  expect_browser_ok(r.path, "report_cps_run", 5);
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

// ------------------------------------------------------------------ data never becomes markup

namespace {

/// A string that would be markup if it reached the page unescaped: a tag and attributes whose
/// names hold "zq", an event handler, quotes of both kinds and ampersands. `n` tells them apart.
std::string hostile(const std::string& n) {
  return "<zq" + n + " zqattr=\"1\" onmouseover='zq()'>&amp;&\"</zq" + n + "><script>zq()</script>";
}

/// A CSV cell holding `s` (quoted, quotes doubled).
std::string csv(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Parses the page with Python's html.parser (the HTML tokenizer of the standard library) and
/// lists what came from data: elements or attributes named zq*, event-handler attributes,
/// <script> elements beyond the page's own one, javascript: URLs. Prints "TEXT n" with the
/// number of text runs that hold the marker (the data did reach the page, as text).
std::string markup_from_data(const fs::path& html) {
  const fs::path py = fs::path(ft4test::tmp_dir()) / "markup_check.py";
  write(py,
        "import sys\n"
        "from html.parser import HTMLParser\n"
        "class P(HTMLParser):\n"
        "    def __init__(self):\n"
        "        super().__init__(convert_charrefs=True); self.bad = []; self.scripts = 0; self.text = 0\n"
        "    def handle_starttag(self, tag, attrs):\n"
        "        if 'zq' in tag: self.bad.append('element <%s>' % tag)\n"
        "        if tag == 'script': self.scripts += 1\n"
        "        for k, v in attrs:\n"
        "            if 'zq' in k or k.startswith('on'): self.bad.append('attribute %s on <%s>' % (k, tag))\n"
        "            if v and 'javascript:' in v.lower(): self.bad.append('javascript: URL in %s' % k)\n"
        "    def handle_startendtag(self, tag, attrs): self.handle_starttag(tag, attrs)\n"
        "    def handle_data(self, data):\n"
        "        if 'zq' in data: self.text += 1\n"
        "p = P(); p.feed(open(sys.argv[1], encoding='utf-8').read()); p.close()\n"
        "if p.scripts != 1: p.bad.append('%d <script> elements (the page has one of its own)' % p.scripts)\n"
        "for b in p.bad: print('BAD', b)\n"
        "print('TEXT', p.text)\n");
  const fs::path out = fs::path(ft4test::tmp_dir()) / "markup_check.txt";
  auto q = [](const std::string& s) {  // a shell word: the paths hold quotes and < >
    std::string w = "'";
    for (char c : s) w += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return w + "'";
  };
  const int rc = sh("/usr/bin/python3 " + q(py.string()) + " " + q(html.string()) + " > " + q(out.string()) + " 2>&1");
  return (rc == 0 ? "" : "python3 failed: ") + read(out);
}

void expect_no_markup_from_data(const fs::path& html, int min_text) {
  const std::string check = markup_from_data(html);
  EXPECT_EQ(check.find("BAD"), std::string::npos) << check;
  EXPECT_EQ(check.find("failed"), std::string::npos) << check;
  const auto t = check.find("TEXT ");
  ASSERT_NE(t, std::string::npos) << check;
  EXPECT_GE(std::stoi(check.substr(t + 5)), min_text) << "the hostile names should show as text: " << check;
}

/// A study folder made by hand (no runs): factors, point ids, a failed point's error, the design
/// text, a run's summary, trace phases and configuration all hold markup.
fs::path hostile_study() {
  const fs::path d = fresh("hostile-study") / "<zqdir a=\"1\">&";
  fs::create_directories(d / "points" / "001");
  const std::string a = hostile("a"), b = hostile("b");
  std::ostringstream design, results;
  design << "# units: A -, B -\npoint," << csv(a + "_coded") << "," << csv(a) << "," << csv(b + "_coded") << ","
         << csv(b) << ",seed,center\n";
  results << "# units: A -, B -, BFE J, SE J, bed_mass kg\npoint," << csv(a) << "," << csv(b)
          << ",BFE,SE,bed_mass,status,error\n";
  const double lv[6][2] = {{0.1, 0.1}, {0.5, 0.1}, {0.1, 0.5}, {0.5, 0.5}, {0.3, 0.3}, {0.3, 0.3}};
  const double bfe[6] = {0.2, 0.5, 0.3, 0.7, 0.45, 0.0};
  for (int i = 0; i < 6; ++i) {
    const int ca = lv[i][0] < 0.2 ? -1 : lv[i][0] > 0.4 ? 1 : 0, cb = lv[i][1] < 0.2 ? -1 : lv[i][1] > 0.4 ? 1 : 0;
    design << i + 1 << "," << ca << "," << lv[i][0] << "," << cb << "," << lv[i][1] << ",1," << (i >= 4) << "\n";
    results << i + 1 << "," << lv[i][0] << "," << lv[i][1] << ",";
    if (i < 5) results << bfe[i] << "," << 0.4 * bfe[i] + 0.01 * i << ",0.1,ok,\n";
    else results << ",,,failed," << csv("simulation failed (exit 3): " + hostile("err")) << "\n";
  }
  write(d / "design.csv", design.str());
  write(d / "results.csv", results.str());
  write(d / "design.txt", "Study " + hostile("desc") + ": 2^2 + 2 centre points\nResolution " + hostile("res") + "\n");
  nlohmann::json s = {{"status", "ok"}, {"BFE_J", 0.2}, {"SE_J", 0.08}, {"bed_mass_kg", 0.1},
                      {"config", hostile("cfg")}, {"ft4dem_version", hostile("ver")}, {"wall_time_s", 1.0},
                      {"particles", 10}, {"time_step_s", 1e-5},
                      {"stages", {{{"name", hostile("stage")}, {"record", "BFE"}, {"energy_J", 0.2}}}}};
  write(d / "points" / "001" / "summary.json", s.dump());
  std::string trace = "# units\nt,phase,blade_height,F,T,E\n";
  for (int i = 0; i < 20; ++i)
    trace += std::to_string(0.001 * (i + 1)) + "," + csv(i < 10 ? hostile("down") : hostile("up")) + "," +
             std::to_string(0.05 - 0.001 * i) + ",0.1,0.01," + std::to_string(0.01 * i) + "\n";
  write(d / "points" / "001" / "trace.csv", trace);
  write(d / "points" / "001" / "config.toml", "# " + hostile("toml") + "\n[bed]\ncount = 10\n");
  return d;
}

}  // namespace

TEST(ReportSafe, MarkupInAStudysNamesErrorsAndFilesRendersAsText) {
  const fs::path d = hostile_study();
  ReportOptions o;
  o.out_dir = (d.parent_path() / "report").string();
  const ReportOutcome r = make_report(d.string(), o);
  ASSERT_TRUE(fs::exists(r.path));
  expect_no_markup_from_data(r.path, 10);
  if (gnuplot_available()) {
    EXPECT_GT(r.figures, 0) << "figures with hostile names are drawn too";
  }
  // In the browser: no script from data runs (zq() would be a console error).
  const fs::path plain = fresh("hostile-study-browser") / "report.html";
  fs::copy_file(r.path, plain);
  expect_browser_ok(plain, "report_hostile_study", 1);
}

TEST(ReportSafe, MarkupInARunFolderRendersAsText) {
  const fs::path d = hostile_study() / "points" / "001";
  ReportOptions o;
  o.out_dir = (d.parent_path() / "run-report").string();
  const ReportOutcome r = make_report(d.string(), o);
  ASSERT_TRUE(fs::exists(r.path));
  expect_no_markup_from_data(r.path, 4);  // the folder, the configuration, the version, a stage
}

TEST(ReportSafe, MarkupInAResultsTableRendersAsText) {
  // The paper's table with a hostile design name, an extra hostile column and a hostile file name.
  const fs::path d = fresh("hostile-table");
  std::string t = read(fs::path(SOURCE_DIR) / "examples" / "wilkinson2017" / "table3.csv");
  // Design names are split at ';' and the cell is not quoted: a variant without ; and ".
  t = std::regex_replace(t, std::regex("half"), "half;<zqdesign zqattr='1' onmouseover='zq()'>&</zqdesign>");
  std::istringstream in(t);
  std::string out;
  bool header = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') line += "," + (header ? std::string("1") : csv(hostile("col"))), header = true;
    out += line + "\n";
  }
  const fs::path csvp = d / "<zqfile a='1'>.csv";
  write(csvp, out);
  ReportOptions o;
  o.out_dir = (d / "report").string();
  const ReportOutcome r = make_report(csvp.string(), o);
  ASSERT_TRUE(fs::exists(r.path));
  expect_no_markup_from_data(r.path, 10);
  if (gnuplot_available()) {
    EXPECT_GT(r.figures, 10) << "figures of the hostile design are drawn too";
  }
  const fs::path plain = fresh("hostile-table-browser") / "report.html";
  fs::copy_file(r.path, plain);
  expect_browser_ok(plain, "report_hostile_table", 10);
}

TEST(ReportSafe, TheMarkupCheckFindsMarkup) {
  const fs::path d = fresh("markup-self-test");
  write(d / "bad.html", "<html><head><script></script></head><body><p>" + hostile("x") + "</p></body></html>");
  const std::string check = markup_from_data(d / "bad.html");
  EXPECT_NE(check.find("BAD element <zqx>"), std::string::npos) << check;
  EXPECT_NE(check.find("BAD attribute onmouseover"), std::string::npos) << check;
  EXPECT_NE(check.find("2 <script> elements"), std::string::npos) << check;
}

// ------------------------------------------------------------------ calibration folders

namespace {

/// A calibration folder of the stand-in (tests/calibrate/stand_in.hpp), written by the
/// calibration driver in-process: 2 parameters, 16 simulations; `ridge` for the function whose
/// two quantities see only mu_s + mu_r.
fs::path calibration_folder(const std::string& name, bool ridge = false) {
  const fs::path d = fresh(name);
  const auto f = ridge ? standin::Function::ridge2 : standin::Function::smooth2;
  const std::uint64_t r = ridge ? 101 : 3;
  const auto t = standin::truth_of(f, r);
  auto in = standin::input(f, t, r, 16, 8, 4);
  in.truth = in.space.to_natural(Eigen::Vector2d(t[0], t[1]));  // the report marks it
  write(d / "base.toml", "[[interactions]]\nfriction = 0.3\nrolling_friction = 0.2\n[bed]\nseed = 1\n");
  in.file = (d / "cal.toml").string();
  in.base = (d / "base.toml").string();
  standin::FunctionSimulator sim(f, r);
  ft4dem::calibrate::DriverOptions o;
  o.out_dir = (d / "out").string();
  ft4dem::calibrate::run_calibration(in, sim, o);
  return d / "out";
}

}  // namespace

TEST(ReportCalibration, CornerConvergenceParityAndRendersInChromium) {
  const fs::path d = calibration_folder("calibration");
  EXPECT_EQ(detect(d.string()).kind, FolderKind::calibration);
  const ReportOutcome r = make_report(d.string());
  EXPECT_EQ(r.kind, FolderKind::calibration);
  EXPECT_EQ(r.completeness, Completeness::complete) << (r.problems.empty() ? "" : r.problems.front());
  const std::string html = read(r.path);
  for (const char* id : {"id=\"calibration\"", "id=\"estimates\"", "id=\"convergence\"", "id=\"surrogates\"",
                         "id=\"simulations\"", "Posterior", "Leave-one-out", "Every simulation"})
    EXPECT_NE(html.find(id), std::string::npos) << id;
  EXPECT_NE(html.find("mu_s"), std::string::npos);
  const auto cj = nlohmann::json::parse(read(d / "calibration.json"));
  const bool inside = cj["posterior"]["truth"]["in_hpd95"].get<bool>();
  EXPECT_NE(html.find(std::string("<strong>The truth</strong> given in the calibration file (mu_s = ")), std::string::npos);
  EXPECT_NE(html.find(std::string("lies <strong>") + (inside ? "inside" : "outside") + "</strong> the 95% region"),
            std::string::npos);
  EXPECT_NE(html.find("green diamond"), std::string::npos);
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  EXPECT_EQ(r.figures, 3);
  EXPECT_EQ(r.figures_failed, 0);
  for (const char* id : {"calibration-corner", "calibration-convergence", "calibration-parity"})
    EXPECT_NE(html.find("<figure id=\"" + std::string(id) + "\">"), std::string::npos) << id;
  expect_browser_ok(r.path, "report_calibration", 3);
}

TEST(ReportCalibration, ARidgeIsShownAsARidge) {
  const fs::path d = calibration_folder("calibration-ridge", true);
  const ReportOutcome r = make_report(d.string());
  const std::string html = read(r.path);
  EXPECT_NE(html.find("A ridge:"), std::string::npos);
  EXPECT_NE(html.find("ridge_*.toml"), std::string::npos);
  EXPECT_NE(html.find("its distance from the ridge's centre line is"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "ridge_1.toml"));
}

TEST(ReportCalibration, UnfinishedOrDamagedCalibrationJson) {
  const fs::path d = calibration_folder("calibration-unfinished");
  auto j = nlohmann::json::parse(read(d / "calibration.json"));
  j["finished"] = false;
  j["stop_reason"] = "the points of round 2 are prepared, not run";
  write(d / "calibration.json", j.dump());
  const ReportOutcome r = make_report(d.string());
  EXPECT_EQ(r.completeness, Completeness::running);
  EXPECT_NE(read(r.path).find("not finished"), std::string::npos);
  write(d / "calibration.json", "{\"schema_version\": 1, \"parameters\": [");
  try {
    make_report(d.string());
    ADD_FAILURE() << "a damaged calibration.json is reported";
  } catch (const ft4dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.json: cannot be read"), std::string::npos) << e.what();
  }
}

TEST(ReportSafe, MarkupInACalibrationRendersAsText) {
  const fs::path d = calibration_folder("calibration-hostile");
  std::string text = read(d / "calibration.json");
  auto replace_all = [&](const std::string& a, const std::string& b) {
    for (auto p = text.find(a); p != std::string::npos; p = text.find(a, p + b.size())) text.replace(p, a.size(), b);
  };
  auto json_inner = [](const std::string& s) {
    const std::string q = nlohmann::json(s).dump();
    return q.substr(1, q.size() - 2);
  };
  replace_all("\"mu_s\"", "\"" + json_inner(hostile("par")) + "\"");
  replace_all("BFE_mJ_per_g", json_inner(hostile("key")));
  auto j = nlohmann::json::parse(text);
  j["description"] = hostile("desc");
  j["stop_reason"] = hostile("stop");
  j["notes"].push_back(hostile("note"));
  j["posterior"]["warnings"].push_back(hostile("warn"));
  j["parameters"][0]["unit"] = hostile("unit");
  j["simulations"][0]["status"] = "failed";
  j["simulations"][0]["error"] = hostile("err");
  write(d / "calibration.json", j.dump());
  ReportOptions o;
  o.out_dir = (d.parent_path() / "report").string();
  const ReportOutcome r = make_report(d.string(), o);
  ASSERT_TRUE(fs::exists(r.path));
  expect_no_markup_from_data(r.path, 8);
  if (gnuplot_available()) {
    EXPECT_EQ(r.figures, 3) << "figures with hostile names are drawn too: " << (r.problems.empty() ? "" : r.problems.back());
  }
  expect_browser_ok(r.path, "report_hostile_calibration", 3);
}
