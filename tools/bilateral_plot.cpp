// bilateral_plot: the evaluation's curves as SVG plots (the paper's Figures 11 and 13).
//
//   bilateral_plot [RESULTS_DIR] [-o DIR]
//
// Reads RESULTS_DIR/curves.csv, scape_curves.csv (if there) and study.csv (written by
// bilateral_eval; default: results)
// and writes DIR/curves.svg and DIR/study.svg (default: the results directory).

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "svg.hpp"

namespace {

const char* const usage =
    "usage: bilateral_plot [RESULTS_DIR] [-o DIR]\n"
    "\n"
    "Plots RESULTS_DIR/curves.csv (fraction of matches below each error, per shape variant and\n"
    "method) and RESULTS_DIR/study.csv (theta x bins) as DIR/curves.svg and DIR/study.svg.\n";

using Table = std::vector<std::vector<std::string>>;

bool read_csv(const std::string& path, Table& rows) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() >= 5) rows.push_back(cells);
  }
  return !rows.empty();
}

double number(const std::string& s) {
  double v = 0;
  return cli::parse_number(s, v) ? v : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string results = "results", out;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "-h" || arg == "--help") {
      std::fputs(usage, stdout);
      return 0;
    } else if ((arg == "-o" || arg == "--output") && a + 1 < argc) {
      out = argv[++a];
    } else if (!arg.empty() && arg[0] != '-') {
      results = arg;
    } else {
      std::fprintf(stderr, "bilateral_plot: bad argument %s (see --help)\n", arg.c_str());
      return 2;
    }
  }
  if (out.empty()) out = results;
  Table curves, study;
  if (!read_csv(results + "/curves.csv", curves) || !read_csv(results + "/study.csv", study)) {
    std::fprintf(
        stderr,
        "bilateral_plot: %s/curves.csv or study.csv missing or empty (run bilateral_eval first)\n",
        results.c_str());
    return 1;
  }
  // curves: variant, method, error, fraction, fraction with flips
  std::map<std::pair<std::string, std::string>, std::vector<std::array<double, 3>>> by;
  for (const auto& r : curves)
    by[{r[0], r[1]}].push_back({number(r[2]), number(r[3]), number(r[4])});
  Table scape;  // Figure 11 (c), (d), when bilateral_eval ran on SCAPE too
  if (read_csv(results + "/scape_curves.csv", scape)) {
    for (const auto& r : scape)
      by[{"scape-" + r[0], r[1]}].push_back({number(r[2]), number(r[3]), number(r[4])});
  }
  const std::vector<std::pair<std::string, svg::Color>> methods = {
      {"bilateral-path", {0.8, 0.1, 0.1}},
      {"bilateral-fuzzy", {0.95, 0.55, 0.1}},
      {"bilateral-path-strips", {0.6, 0.3, 0.6}},
      {"bilateral-oriented", {0.1, 0.6, 0.2}},
      {"bilateral-oriented-strips", {0.0, 0.35, 0.1}},
      {"geodesic-40", {0.35, 0.6, 0.9}},
      {"geodesic-60", {0.15, 0.4, 0.8}},
      {"geodesic-100", {0.05, 0.1, 0.35}},
      {"sihks", {0.5, 0.5, 0.5}}};
  std::vector<std::pair<std::string, std::string>> panels = {{"complete", "TOSCA, complete pairs"},
                                                             {"cut40", "TOSCA, A cut by 40%"},
                                                             {"cut60", "TOSCA, A cut by 60%"},
                                                             {"holes", "TOSCA, A with holes"}};
  if (!scape.empty()) panels.push_back({"scape-complete", "SCAPE, complete pairs"});
  svg::Canvas canvas(1100, 76 + 190.0 * static_cast<double>(panels.size()));
  canvas.text(550, 22,
              "Correspondence error (paper Figure 11): share of matches below each error, top 50%",
              15, "middle", true);
  std::vector<svg::Series> legend[2];  // bilateral maps, then the geodesic baseline
  for (const auto& [method, color] : methods) {
    const bool geodesic = method.rfind("bilateral", 0) != 0;  // the single-point baselines
    legend[geodesic].push_back({method, color, geodesic ? "5,3" : "", {}});
  }
  svg::legend_row(canvas, 30, 40, legend[0], 210);
  svg::legend_row(canvas, 30, 56, legend[1], 210);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    for (int flips = 0; flips < 2; ++flips) {
      std::vector<svg::Series> series;
      for (const auto& [method, color] : methods) {
        svg::Series s{method, color, method.rfind("bilateral", 0) != 0 ? "5,3" : "", {}};
        for (const auto& row : by[{panels[p].first, method}])
          s.points.push_back({row[0], flips ? row[2] : row[1]});
        series.push_back(s);
      }
      const double x = flips * 550.0, y = 66 + 190.0 * static_cast<double>(p);
      svg::plot(canvas, x, y, 540, 185, series, 0.25, 1.0,
                panels[p].second + (flips ? ", symmetric flips accepted" : ""),
                p + 1 == panels.size() ? "error (geodesic distance / sqrt(area))" : "", "", 5, true,
                false);
    }
  }
  if (!canvas.save(out + "/curves.svg")) {
    std::fprintf(stderr, "bilateral_plot: cannot write %s/curves.svg\n", out.c_str());
    return 1;
  }
  // study: theta, bins, error, fraction, fraction with flips -> share at 0.10 against theta
  std::map<std::string, std::vector<std::array<double, 2>>> at10;
  for (const auto& r : study) {
    if (std::abs(number(r[2]) - 0.10) < 1e-9) at10[r[1]].push_back({number(r[0]), number(r[4])});
  }
  svg::Canvas s2(560, 330);
  std::vector<svg::Series> series;
  const svg::Color colors[] = {{0.2, 0.5, 0.9}, {0.8, 0.1, 0.1}, {0.2, 0.6, 0.2}};
  std::size_t k = 0;
  for (const auto& bins : {std::string("10"), std::string("20"), std::string("30")}) {
    series.push_back({bins + " bins", colors[k++ % 3], "", at10[bins]});
  }
  svg::plot(s2, 0, 0, 560, 320, series, 0.5, 1.0, "Figure 13 on 40% cuts: share with error <= 0.10",
            "theta (region width / d(p,q))", "", 5);
  if (!s2.save(out + "/study.svg")) return 1;
  std::printf("bilateral_plot: wrote %s/curves.svg and %s/study.svg\n", out.c_str(), out.c_str());
  return 0;
}
