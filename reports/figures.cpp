#include "reports/figures.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"
#include "reports/files.hpp"

namespace heliwake::reports {

namespace {

namespace fs = std::filesystem;

/// Fixed colour per configuration (same in every figure).
std::string colour(const std::string& config) {
  static const std::map<std::string, std::string> colours{
      {"off", "#000000"}, {"ht", "#d62728"}, {"vf", "#ff7f0e"}, {"tr", "#2ca02c"},
      {"tb", "#1f77b4"},  {"cw", "#9467bd"}, {"all", "#8c564b"}};
  const auto it = colours.find(config);
  return it == colours.end() ? "#7f7f7f" : it->second;
}

std::string header(const std::string& name, const std::string& title, const std::string& data,
                   int width, int height) {
  if (title.find('\'') != std::string::npos)
    throw std::logic_error("figure title with a quote: " + title);
  std::ostringstream s;
  s << "# heliwake figure: " << title << "\n"
    << "# Data: " << data << " (columns: docs/formats.md). Render: cd figures && gnuplot " << name
    << ".gp\n"
    << "if (!exists(\"outfile\")) outfile = '" << name << ".svg'\n"
    << "set terminal svg size " << width << "," << height
    << " noenhanced font 'Arial,11' background rgb 'white'\n"
    << "set output outfile\n"
    << "set datafile separator ','\n"
    << "set grid\n"
    << "set key outside right top\n";
  return s.str();
}

/// A filter expression: `value` where all conditions hold, NaN elsewhere (NaN breaks the line,
/// so a failed point is a gap, never an interpolation).
std::string pick(const std::vector<std::string>& conditions, const std::string& value) {
  std::string c;
  for (const auto& k : conditions) c += (c.empty() ? "" : " && ") + k;
  return "((" + c + ") ? " + value + " : NaN)";
}

std::string eq(int column, const std::string& text) {
  return "strcol(" + std::to_string(column) + ") eq '" + text + "'";
}

/// One `plot` command over several series.
std::string plot(const std::vector<std::string>& series) {
  std::string s = "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) s += (i ? ", \\\n     " : "") + series[i];
  return s + "\n";
}

std::string series(const std::string& file, const std::string& x, const std::string& y,
                   const std::string& style, const std::string& title) {
  return "'" + file + "' using " + x + ":" + y + " " + style + " title '" + title + "'";
}

// trim.csv columns (1-based).
constexpr int kTrimSpeed = 1, kTrimConfig = 2, kTrimConverged = 3;

Figure trim_figure(const StudyData& d, const std::string& name, const std::string& title,
                   const std::vector<std::pair<int, std::string>>& panels) {
  Figure f{name, title, "", ""};
  std::string s = header(name, title, "../trim.csv", 1100, 800);
  s += "set multiplot layout 2,2 title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'airspeed (kt)'\n";
  for (const auto& [column, label] : panels) {
    s += "set ylabel '" + label + "'\n";
    std::vector<std::string> lines;
    for (const auto& c : d.settings.configs)
      lines.push_back(
          series("../trim.csv", "1",
                 pick({eq(kTrimConfig, c), "$" + std::to_string(kTrimConverged) + " == 1"},
                      "$" + std::to_string(column)),
                 "with linespoints pt 7 ps 0.5 lc rgb '" + colour(c) + "'", c));
    s += plot(lines);
  }
  s += "unset multiplot\n";
  f.script = s;
  (void)kTrimSpeed;
  return f;
}

Figure factors_figure(const StudyData& d) {
  const std::string config = std::find(d.settings.configs.begin(), d.settings.configs.end(),
                                       "all") != d.settings.configs.end()
                                 ? "all"
                                 : d.settings.configs.front();
  const std::string title = "geometric wake influence factors (trims of config " + config + ")";
  Figure f{"wake_factors", title, "", ""};
  std::string s = header(f.name, title, "../trim.csv", 900, 550);
  s += "set title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'airspeed (kt)'\nset ylabel 'influence factor (-)'\nset yrange [-0.05:1.05]\n";
  const std::array<std::pair<int, const char*>, 5> cols{
      {{20, "HT"}, {21, "VF"}, {22, "TR"}, {23, "TB"}, {24, "CW"}}};
  const std::array<const char*, 5> colours{"#d62728", "#ff7f0e", "#2ca02c", "#1f77b4", "#9467bd"};
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < cols.size(); ++k)
    lines.push_back(series(
        "../trim.csv", "1",
        pick({eq(kTrimConfig, config), "$3 == 1"}, "$" + std::to_string(cols[k].first)),
        std::string("with linespoints pt 7 ps 0.5 lc rgb '") + colours[k] + "'", cols[k].second));
  s += plot(lines);
  f.script = s;
  return f;
}

/// One index block of a .dat extract: a comment line, then rows of comma-separated numbers (the
/// scripts' datafile separator).
void data_block(std::string& data, int& index, const std::string& comment,
                const std::vector<std::vector<double>>& columns) {
  data += "# index " + std::to_string(index++) + ": " + comment + "\n";
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      data += (c ? "," : "") + format_number(columns[c][k]);
    data += "\n";
  }
  data += "\n\n";  // two blank lines end a gnuplot index block
}

/// `'<name>.dat' index K using 1:2 STYLE title 'T'`.
std::string indexed(const std::string& name, int index, const std::string& use,
                    const std::string& style, const std::string& title) {
  return "'" + name + ".dat' index " + std::to_string(index) + " using " + use + " " + style +
         " title '" + title + "'";
}

std::vector<std::vector<double>> poles(const std::vector<ModeRecord>& modes) {
  std::vector<std::vector<double>> cols(2);
  for (const auto& m : modes) {
    cols[0].push_back(m.real);
    cols[1].push_back(m.imag);
  }
  return cols;
}

Figure eigenvalue_figure(const StudyData& d) {
  const std::string title = "flight-mechanics eigenvalues (8-state model) over the speed sweep";
  Figure f{"eigenvalues_reduced", title, "", ""};
  std::string s = header(f.name, title, f.name + ".dat (extract of ../eigenvalues.csv)", 1000, 700);
  s += "set title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'real (1/s)'\nset ylabel 'imag (rad/s)'\n";
  std::vector<std::string> lines;
  int index = 0;
  for (const auto& c : d.configs) {
    std::vector<ModeRecord> all;
    for (const auto& p : c.points)
      all.insert(all.end(), p.reduced_modes.begin(), p.reduced_modes.end());
    lines.push_back(indexed(f.name, index, "1:2",
                            "with points pt 6 ps 0.7 lc rgb '" + colour(c.config) + "'", c.config));
    data_block(f.data, index, c.config + " reduced-model eigenvalues, every speed (real imag)",
               poles(all));
  }
  s += lines.empty() ? std::string("plot 0 notitle\n") : plot(lines);
  f.script = s;
  return f;
}

Figure rootlocus_figure(const StudyData& d, double speed) {
  const std::string sp = format_number(speed);
  const std::string title =
      "root locus at " + sp + " kt (x wake off, o wake on, dots: activation 0 to 1)";
  Figure f{"rootlocus_" + sp + "kt", title, "", ""};
  std::string s = header(f.name, title, f.name + ".dat (extract of ../rootlocus.csv)", 1400, 650);
  s += "set multiplot layout 1,2 title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'real (1/s)'\nset ylabel 'imag (rad/s)'\n";
  std::vector<std::string> lines;
  int index = 0;
  // 'x': the wake-off poles of the first configuration with a locus at this speed.
  for (const auto& c : d.configs) {
    const auto it = std::find_if(c.loci.begin(), c.loci.end(), [&](const LocusRecord& l) {
      return l.speed_kt == speed && !l.off_modes.empty();
    });
    if (it == c.loci.end()) continue;
    lines.push_back(
        indexed(f.name, index, "1:2", "with points pt 2 ps 1.5 lw 2 lc rgb '#000000'", "off (x)"));
    data_block(f.data, index, "wake-off poles x (real imag)", poles(it->off_modes));
    break;
  }
  for (const auto& c : d.configs)
    for (const auto& l : c.loci) {
      if (l.speed_kt != speed) continue;
      std::vector<ModeRecord> along;
      for (const auto& step : l.modes) along.insert(along.end(), step.begin(), step.end());
      lines.push_back(indexed(f.name, index, "1:2",
                              "with points pt 7 ps 0.3 lc rgb '" + colour(c.config) + "'",
                              c.config + " locus"));
      data_block(f.data, index, c.config + " continuous locus, every activation step (real imag)",
                 poles(along));
      lines.push_back(indexed(f.name, index, "1:2",
                              "with points pt 6 ps 1.5 lw 2 lc rgb '" + colour(c.config) + "'",
                              c.config + " (o)"));
      data_block(f.data, index, c.config + " wake-on poles o (real imag)", poles(l.on_modes));
    }
  if (lines.empty()) lines.push_back("0 notitle");
  s += "set title 'all flight-mechanics poles'\nset key off\n" + plot(lines);
  s += "set title 'slow modes'\nset key outside right top\nset xrange [-1.5:0.5]\nset yrange "
       "[-1.6:1.6]\n" +
       plot(lines);
  s += "unset multiplot\n";
  f.script = s;
  return f;
}

Figure bode_figure(const StudyData& d, double speed) {
  const std::string sp = format_number(speed);
  const std::string title = "on-axis frequency responses of the 18-state model at " + sp + " kt";
  Figure f{"bode_" + sp + "kt", title, "", ""};
  std::string s = header(f.name, title, f.name + ".dat (extract of ../bode.csv)", 1500, 800);
  s += "set multiplot layout 2,4 title '" + d.case_info.name + ": " + title + "'\n";
  s += "set logscale x\nset xlabel 'omega (rad/s)'\nset key off\n";
  const std::array<std::array<const char*, 3>, 4> channels{{{"p", "theta1c", "(deg/s)/deg"},
                                                            {"q", "theta1s", "(deg/s)/deg"},
                                                            {"r", "theta0_tr", "(deg/s)/deg"},
                                                            {"w", "theta0", "(m/s)/deg"}}};
  // Data: one block per (channel, config): omega_rad_s magnitude_db phase_deg.
  std::map<std::pair<std::string, std::string>, int> block;
  int index = 0;
  for (const auto& ch : channels)
    for (const auto& c : d.configs)
      for (const auto& b : c.bode)
        if (b.speed_kt == speed)
          for (const auto& bc : b.channels)
            if (bc.output == ch[0]) {
              block[{ch[0], c.config}] = index;
              data_block(f.data, index,
                         std::string(ch[0]) + "/" + ch[1] + " " + c.config +
                             " (omega_rad_s magnitude_db phase_deg)",
                         {b.omega_rad_s, bc.magnitude_db, bc.phase_deg});
            }
  for (const int column : {2, 3})
    for (const auto& ch : channels) {
      s += (column == 2 && ch[0] == channels[0][0]) ? "set key inside bottom left\n"
                                                    : "set key off\n";
      s += std::string("set title '") + ch[0] + "/" + ch[1] + "'\n";
      s += column == 2 ? std::string("set ylabel 'magnitude (dB re ") + ch[2] + ")'\n"
                       : std::string("set ylabel 'phase (deg)'\n");
      std::vector<std::string> lines;
      for (const auto& c : d.settings.configs) {
        const auto it = block.find({ch[0], c});
        if (it == block.end()) continue;
        lines.push_back("'" + f.name + ".dat' index " + std::to_string(it->second) +
                        " using 1:" + std::to_string(column) + " with lines lw 1.5 lc rgb '" +
                        colour(c) + "' title '" + c + "'");
      }
      s += lines.empty() ? std::string("plot 0 notitle\n") : plot(lines);
    }
  s += "unset multiplot\n";
  f.script = s;
  return f;
}

Figure doublet_figure(const StudyData& d, const std::string& input) {
  const std::string sp = format_number(d.settings.doublet_speed_kt);
  const std::string title = format_number(d.settings.doublet_amplitude_deg) + " deg " + input +
                            " doublet at " + sp + " kt (solid nonlinear, dashed linear)";
  Figure f{"doublet_" + input, title, "", ""};
  std::string s =
      header(f.name, title, f.name + ".dat (extract of ../time_response.csv)", 1200, 800);
  s += "set multiplot layout 2,2 title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 't (s)'\nset key off\n";
  // Data: one block per (config, model): t_s p_deg_s q_deg_s r_deg_s w_m_s.
  constexpr double kR2D = 180.0 / 3.14159265358979323846;
  std::map<std::pair<std::string, bool>, int> block;
  int index = 0;
  for (const auto& c : d.configs)
    for (const auto& r : c.responses)
      if (r.input == input)
        for (const bool linear : {false, true}) {
          const Eigen::MatrixXd& m = linear ? r.linear : r.nonlinear;
          std::vector<std::vector<double>> cols(5);
          cols[0] = r.t_s;
          for (std::size_t k = 0; k < r.t_s.size(); ++k) {
            const auto row = static_cast<Eigen::Index>(k);
            cols[1].push_back(m(row, 2) * kR2D);  // p (kFlightMechanicsStates order)
            cols[2].push_back(m(row, 3) * kR2D);  // q
            cols[3].push_back(m(row, 4) * kR2D);  // r
            cols[4].push_back(m(row, 7));         // w
          }
          block[{c.config, linear}] = index;
          data_block(f.data, index,
                     c.config + (linear ? " linear" : " nonlinear") +
                         " (t_s p_deg_s q_deg_s r_deg_s w_m_s)",
                     cols);
        }
  const std::array<std::pair<int, const char*>, 4> outputs{
      {{2, "p (deg/s)"}, {3, "q (deg/s)"}, {4, "r (deg/s)"}, {5, "w (m/s)"}}};
  for (const auto& [column, label] : outputs) {
    s += column == 2 ? "set key inside top right\n"
                     : "set key off\n";  // one legend, in the first panel
    s += std::string("set ylabel '") + label + "'\n";
    std::vector<std::string> lines;
    for (const auto& c : d.settings.configs)
      for (const bool linear : {false, true}) {
        const auto it = block.find({c, linear});
        if (it == block.end()) continue;
        lines.push_back("'" + f.name + ".dat' index " + std::to_string(it->second) +
                        " using 1:" + std::to_string(column) +
                        (linear ? " with lines dt 2" : " with lines lw 1.5") + " lc rgb '" +
                        colour(c) + "' title '" + c + (linear ? " linear" : "") + "'");
      }
    s += lines.empty() ? std::string("plot 0 notitle\n") : plot(lines);
  }
  s += "unset multiplot\n";
  f.script = s;
  return f;
}

Figure loads_figure(const StudyData& d, int target) {
  const auto ti = static_cast<std::size_t>(target);
  const auto ci = static_cast<std::size_t>(model::kWakeTargetComponent[ti]);
  const std::string component = model::kComponentNames[ci];
  const std::string title =
      component + " load changes due to wake activation (config minus off, at trim)";
  Figure f{"loads_" + std::string(model::kWakeTargetNames[ti]), title, "", ""};
  std::string s =
      header(f.name, title, f.name + ".dat (extract of ../component_loads.csv)", 1400, 800);
  s += "set multiplot layout 2,3 title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'airspeed (kt)'\nset key off\n";
  // Data: one block per configuration: speed_kt dfx dfy dfz dl dm dn (NaN where a trim failed).
  const ConfigResult* off = d.find("off");
  std::vector<std::pair<std::string, int>> blocks;
  int index = 0;
  for (const auto& c : d.configs) {
    if (c.config == "off" || off == nullptr) continue;
    std::vector<std::vector<double>> cols(7);
    for (std::size_t i = 0; i < c.points.size() && i < off->points.size(); ++i) {
      const PointRecord& p = c.points[i];
      const PointRecord& q = off->points[i];
      const bool ok = p.converged && q.converged;
      cols[0].push_back(p.speed_kt);
      for (int k = 0; k < 3; ++k) {
        cols[static_cast<std::size_t>(1 + k)].push_back(
            ok ? p.loads[ci].force_B[k] - q.loads[ci].force_B[k] : kNaN);
        cols[static_cast<std::size_t>(4 + k)].push_back(
            ok ? p.loads[ci].moment_B[k] - q.loads[ci].moment_B[k] : kNaN);
      }
    }
    blocks.push_back({c.config, index});
    data_block(f.data, index, "delta_" + c.config + " (speed_kt fx_n fy_n fz_n l_nm m_nm n_nm)",
               cols);
  }
  const std::array<const char*, 6> labels{"delta fx (N)",  "delta fy (N)",  "delta fz (N)",
                                          "delta l (N m)", "delta m (N m)", "delta n (N m)"};
  for (std::size_t k = 0; k < labels.size(); ++k) {
    s += k == 0 ? "set key inside top left\n" : "set key off\n";  // one legend, in the first panel
    s += std::string("set ylabel '") + labels[k] + "'\n";
    std::vector<std::string> lines;
    for (const auto& [config, i] : blocks)
      lines.push_back(indexed(f.name, i, "1:" + std::to_string(k + 2),
                              "with linespoints pt 7 ps 0.5 lc rgb '" + colour(config) + "'",
                              config));
    s += lines.empty() ? std::string("plot 0 notitle\n") : plot(lines);
  }
  s += "unset multiplot\n";
  f.script = s;
  return f;
}

Figure wake_figure(const StudyData& d, double speed) {
  const std::string config = std::find(d.settings.configs.begin(), d.settings.configs.end(),
                                       "all") != d.settings.configs.end()
                                 ? "all"
                                 : d.settings.configs.front();
  const std::string sp = format_number(speed);
  const std::string title =
      "wake side view at " + sp + " kt (TPP axes, trim of config " + config + ")";
  Figure f{"wake_side_" + sp + "kt", title, "", ""};
  std::string s = header(
      f.name, title,
      f.name + ".dat (extract of ../wake_geometry.csv and configs/" + config + ".json)", 1000, 600);
  s += "set title '" + d.case_info.name + ": " + title + "'\n";
  s += "set xlabel 'x_TPP, aft of the hub (m)'\nset ylabel 'z_TPP, up (m)'\n";
  const ConfigResult* c = d.find(config);
  const PointRecord* p = nullptr;
  if (c != nullptr)
    for (const auto& q : c->points)
      if (q.speed_kt == speed && q.converged) p = &q;
  if (p == nullptr) {
    s += "set label 1 'trim failed at this speed' at graph 0.5, 0.5 center\nplot 0 notitle\n";
    f.script = s;
    return f;
  }
  // Block 0: wake stations (x_mid, z = -depth, x_mid - R, x_mid + R); block 1: the wake targets'
  // reference points (x, z, name).
  std::vector<std::vector<double>> cols(4);
  for (const auto& st : p->wake) {
    cols[0].push_back(st.x_mid);
    cols[1].push_back(-st.depth);
    cols[2].push_back(st.x_mid - st.radius);
    cols[3].push_back(st.x_mid + st.radius);
  }
  int index = 0;
  data_block(f.data, index, "wake stations (x_mid_m, z_m = -depth, x_mid - radius, x_mid + radius)",
             cols);
  f.data += "# index 1: wake targets' reference points (x_m, z_m, name)\n";
  for (std::size_t k = 0; k < p->target_T.size(); ++k)
    f.data += format_number(p->target_T[k].x()) + "," + format_number(p->target_T[k].z()) + "," +
              model::kWakeTargetNames[k] + "\n";
  f.data += "\n\n";
  s += plot(
      {"'" + f.name + ".dat' index 0 using 1:2 with lines lw 2 lc rgb '#000000' title 'midline'",
       "'" + f.name + ".dat' index 0 using 3:2 with lines lc rgb '#1f77b4' title 'wake edge'",
       "'" + f.name + ".dat' index 0 using 4:2 with lines lc rgb '#1f77b4' notitle",
       "'" + f.name +
           ".dat' index 1 using 1:2 with points pt 7 ps 1 lc rgb '#d62728' title 'wake targets'",
       "'" + f.name + ".dat' index 1 using 1:2:3 with labels offset 0.8,0.8 notitle"});
  f.script = s;
  return f;
}

/// Text of the user's for a gnuplot string: printable ASCII without quotes or backslashes, at
/// most 100 characters.
std::string hq_plain(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (out.size() >= 100) {
      out += "...";
      break;
    }
    out += (ch >= 0x20 && ch < 0x7f && ch != '\'' && ch != '"' && ch != '\\') ? ch : '?';
  }
  return out;
}

/// --hq-boundaries: chart `index` of the user's file with the measured points it applies to.
Figure hq_figure(const StudyData& d, std::size_t index) {
  const analysis::HqBoundaries& b = d.hq->boundaries;
  const analysis::HqChart& chart = b.charts[index];
  const bool bandwidth = chart.plane == analysis::HqPlane::kBandwidth;
  const std::string title = "handling-qualities chart " + chart.name +
                            " (user boundaries): " + chart.subject + ", task class " +
                            chart.task_class + ", " + format_number(chart.speed_from_kt) +
                            " <= V < " + format_number(chart.speed_below_kt) + " kt";
  Figure f{"hq_" + chart.name, title, "", ""};
  std::string s =
      header(f.name, title,
             f.name + ".dat (the chart's polygons; points of ../handling_qualities.csv)", 900, 650);
  // Two title lines (double quotes: the \\n is a line break); the file's text is plain ASCII.
  s += "set title \"" + hq_plain(d.case_info.name) + ": chart " + chart.name +
       " (user boundaries)\\n" + chart.subject + ", task class " + chart.task_class + ", " +
       format_number(chart.speed_from_kt) + " <= V < " + format_number(chart.speed_below_kt) +
       " kt\"\n";
  s += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  s += "set label 1 'boundaries: " + hq_plain(chart.source) + "' at screen 0.01,0.015 font ',8'\n";
  s += bandwidth ? "set xlabel 'omega_BW (rad/s)'\nset ylabel 'tau_p (s)'\n"
                 : "set xlabel 'damping ratio (-)'\nset ylabel 'omega_n (rad/s)'\n";
  static const char* const level_colour[] = {"", "#1a9850", "#fdae61", "#d73027"};
  std::vector<std::string> lines;
  int block = 0;
  bool titled[4] = {false, false, false, false};
  for (std::size_t k = 0; k < chart.polygons.size(); ++k) {
    const analysis::HqPolygon& p = chart.polygons[k];
    std::vector<std::vector<double>> cols(2);
    for (const auto& v : p.vertices) {
      cols[0].push_back(v[0]);
      cols[1].push_back(v[1]);
    }
    const std::string level = std::to_string(p.level);
    // One key entry per Level.
    lines.push_back("'" + f.name + ".dat' index " + std::to_string(block) +
                    " using 1:2 with lines lw 2 dt 2 lc rgb '" + level_colour[p.level] + "' " +
                    (titled[p.level] ? std::string("notitle") : "title 'Level " + level + "'"));
    titled[p.level] = true;
    data_block(f.data, block, "polygon " + std::to_string(k) + ", Level " + level + " (x y)", cols);
  }
  for (const auto& c : d.configs) {
    std::vector<std::vector<double>> cols(3);
    for (const HqMeasured& m : hq_measured(c, b))
      if (analysis::find_hq_chart(b, m.plane, m.subject, chart.task_class, m.speed_kt) ==
              static_cast<int>(index) &&
          std::isfinite(m.x) && std::isfinite(m.y)) {
        cols[0].push_back(m.x);
        cols[1].push_back(m.y);
        cols[2].push_back(m.speed_kt);
      }
    if (cols[0].empty()) continue;
    lines.push_back(indexed(f.name, block, "1:2",
                            "with points pt 7 ps 1 lc rgb '" + colour(c.config) + "'", c.config));
    lines.push_back("'" + f.name + ".dat' index " + std::to_string(block) +
                    " using 1:2:(sprintf('%g kt', $3)) with labels offset 1.5,0.6 font ',8' "
                    "tc rgb '" +
                    colour(c.config) + "' notitle");
    data_block(f.data, block, c.config + " measured points (x y speed_kt)", cols);
  }
  s += plot(lines);
  f.script = s;
  return f;
}

}  // namespace

std::vector<Figure> figure_scripts(const StudyData& d) {
  std::vector<Figure> out;
  out.push_back(trim_figure(
      d, "trim_controls", "trimmed controls vs airspeed",
      {{6, "theta0 (deg)"}, {7, "theta1s (deg)"}, {8, "theta1c (deg)"}, {9, "theta0_tr (deg)"}}));
  out.push_back(trim_figure(d, "trim_attitudes", "trimmed attitudes, power and inflow vs airspeed",
                            {{10, "phi (deg)"},
                             {11, "theta (deg)"},
                             {19, "main-rotor power (kW)"},
                             {18, "lambda0 (-)"}}));
  out.push_back(factors_figure(d));
  out.push_back(eigenvalue_figure(d));
  const bool wake_on = std::any_of(d.settings.configs.begin(), d.settings.configs.end(),
                                   [](const std::string& c) { return c != "off"; });
  for (double speed : d.settings.detail_speeds_kt) {
    if (wake_on) out.push_back(rootlocus_figure(d, speed));
    out.push_back(bode_figure(d, speed));
    out.push_back(wake_figure(d, speed));
  }
  for (const auto& info : model::kControlTable)
    out.push_back(doublet_figure(d, std::string(info.name)));
  if (d.find("off") != nullptr && wake_on)
    for (int k = 0; k < model::kWakeTargetCount; ++k) out.push_back(loads_figure(d, k));
  if (d.hq)
    for (std::size_t i = 0; i < d.hq->boundaries.charts.size(); ++i) out.push_back(hq_figure(d, i));
  return out;
}

PoolTask gnuplot_task(const fs::path& working_dir, const std::string& script,
                      const std::string& outfile, double cost) {
  PoolTask t;
  t.name = "gnuplot " + script;
  t.cost = cost;
  t.argv = {"gnuplot", "-e", "outfile='" + outfile + "'", script};
  t.working_dir = working_dir;
  return t;
}

int run_gnuplot(const fs::path& working_dir, const std::string& script,
                const std::string& outfile) {
  return run_pool({gnuplot_task(working_dir, script, outfile)}, 1).at(0).status;
}

std::vector<std::string> write_figure_sources(const fs::path& dir,
                                              const std::vector<Figure>& figures) {
  std::vector<std::string> files;
  for (const auto& f : figures) {
    if (!f.data.empty()) {
      write_atomic(dir / "figures" / (f.name + ".dat"), f.data);
      files.push_back("figures/" + f.name + ".dat");
    }
    write_atomic(dir / "figures" / (f.name + ".gp"), f.script);
    files.push_back("figures/" + f.name + ".gp");
  }
  return files;
}

std::vector<PoolTask> render_tasks(const fs::path& dir, const std::vector<Figure>& figures) {
  std::vector<PoolTask> tasks;
  for (const auto& f : figures)
    // Cost: gnuplot's start-up plus its data (measured: ~20 ms + ~1 ms per 10 kB of data).
    tasks.push_back(gnuplot_task(dir / "figures", f.name + ".gp", f.name + ".svg" + kPartialSuffix,
                                 0.02 + 1e-7 * static_cast<double>(f.data.size())));
  return tasks;
}

namespace {
const char* const kRenderHow =
    "install gnuplot (Debian: apt-get install gnuplot-nox) and run "
    "`cd figures && for f in *.gp; do gnuplot \"$f\"; done`";
}  // namespace

void finish_figures(const fs::path& dir, FigureSet& set, const std::vector<int>& status) {
  const fs::path figures = dir / "figures";
  std::vector<std::string> failed;
  bool missing = false;
  std::error_code ec;
  for (std::size_t i = 0; i < set.figures.size(); ++i) {
    const std::string svg = set.figures[i].name + ".svg";
    const fs::path partial = figures / (svg + kPartialSuffix);
    if (status[i] == 0 && fs::exists(partial, ec)) {
      fs::rename(partial, figures / svg, ec);
      if (!ec) {
        set.files.push_back("figures/" + svg);
        continue;
      }
    }
    fs::remove(partial, ec);
    if (status[i] == 127) missing = true;
    failed.push_back(set.figures[i].name);
  }
  if (missing) {
    // gnuplot is not installed: all or nothing.
    for (const auto& g : set.figures) fs::remove(figures / (g.name + ".svg"), ec);
    set.files.erase(std::remove_if(set.files.begin(), set.files.end(),
                                   [](const std::string& n) { return n.ends_with(".svg"); }),
                    set.files.end());
    set.note =
        std::string("gnuplot was not found; the data and scripts are written: ") + kRenderHow;
    set.rendered = false;
  } else {
    set.rendered = failed.empty();
    set.note = failed.empty() ? "rendered with gnuplot" : "gnuplot failed on";
    for (const auto& n : failed) set.note += " " + n;
  }
  std::sort(set.files.begin(), set.files.end());
}

void note_not_rendered(FigureSet& set) {
  set.note = std::string("not rendered (--no-figures); to render: ") + kRenderHow;
  std::sort(set.files.begin(), set.files.end());
}

FigureSet write_figures(const fs::path& dir, const StudyData& d, bool render, int jobs) {
  FigureSet set;
  set.figures = figure_scripts(d);
  set.files = write_figure_sources(dir, set.figures);
  if (!render) {
    note_not_rendered(set);
    return set;
  }
  // Render up to `jobs` scripts at a time; each writes NAME.svg.partial, renamed when it succeeds.
  const std::vector<PoolOutcome> outcomes = run_pool(render_tasks(dir, set.figures), jobs);
  std::vector<int> status;
  for (const auto& o : outcomes) status.push_back(o.status);
  finish_figures(dir, set, status);
  return set;
}

}  // namespace heliwake::reports
