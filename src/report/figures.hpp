#pragma once
/// The paper's figures (Wilkinson et al. 2017, Figs 3-12) as gnuplot scripts with their data:
/// each function returns a report::Figure to be drawn by report::Gnuplot. Axes carry names and
/// units; factor and term names use gnuplot's enhanced text (μ_{s}).
#include <string>
#include <vector>

#include "analysis/pca.hpp"
#include "report/gnuplot.hpp"
#include "report/run_data.hpp"

namespace ft4dem::report {

/// One run's trace with a legend label.
struct TraceSeries {
  std::string label;
  Trace trace;
};

/// Fig. 3: blade force, torque and flow energy against time since the start of the test, one
/// curve per run, the stroke change marked.
Figure trace_figure(const std::string& id, const std::vector<TraceSeries>& series);

/// One stroke's energy gradient (energy_gradient.csv): blade height (m) and gradient (J/m).
struct GradientCurve {
  std::string stage;
  std::vector<double> height, gradient;
};

/// The energy gradient of each stroke against blade height, as the FT4 shows it (mJ/mm
/// against mm), one curve per stroke.
Figure energy_gradient_figure(const std::string& id, const std::vector<GradientCurve>& curves);

/// The compressibility test (summary.json "compressibility"): compressibility (%) against the
/// normal stress (Pa), from the split height and from the surface the piston found.
struct CompressibilityCurve {
  std::vector<double> stress, from_split, from_surface;
};
Figure compressibility_figure(const std::string& id, const CompressibilityCurve& curve);

/// The shear cell's or wall-friction test's points (shear stress against normal stress, Pa) and
/// the fitted locus tau = intercept + slope sigma.
struct LocusPlot {
  std::vector<double> sigma, tau;          ///< the points the locus is fitted to
  std::vector<double> pre_sigma, pre_tau;  ///< pre-shear points
  double intercept = 0.0, slope = 0.0;
  std::string title;
};
Figure locus_figure(const std::string& id, const LocusPlot& plot);

/// A factor of a design: its name, unit and the natural values at coded -1, 0, +1.
struct FactorInfo {
  std::string name;
  std::string unit;  ///< "-" or "1" for dimensionless
  double low = 0, centre = 0, high = 0;
  bool log = false;  ///< levels spaced on a log scale (Y, k)
  /// Coded level (-1..+1) of a natural value.
  double coded(double x) const;
  /// "μ_{s}" or "Y, Pa" for an axis.
  std::string axis_label() const;
};

/// One usable run for the effect plots.
struct EffectRun {
  std::string label;               ///< point id
  std::vector<double> coded;       ///< per factor
  std::vector<double> responses;   ///< per response
};

/// Figs 4-7: for one factor, each response against the factor's level (all runs as points;
/// runs that differ only in this factor joined by a line; the mean at each level in bold).
Figure effect_figure(const std::string& id, const std::vector<FactorInfo>& factors, std::size_t factor,
                     const std::vector<std::string>& responses,
                     const std::vector<std::string>& response_units, const std::vector<EffectRun>& runs);

/// Fig. 9: normalised Jacobian norms of the final models' terms, one bar group per term and
/// one bar per design (0 where the term was eliminated).
Figure norms_figure(const std::string& id, const std::string& response,
                    const std::vector<std::string>& designs, const std::vector<std::string>& terms,
                    const std::vector<std::vector<double>>& norms /* [design][term], NaN absent */);

/// One design's points for a parity plot.
struct ParitySeries {
  std::string design;
  std::vector<double> observed, fitted;
  std::vector<std::string> labels;  ///< empty: no labels
};

/// Fig. 10: model against simulation with the line of equality.
Figure parity_figure(const std::string& id, const std::string& response, const std::string& unit,
                     const std::vector<ParitySeries>& series);

/// Figs 11-12: PC1-PC2 scores of the runs (labelled, coloured by the response) and the
/// variables' loadings as arrows (top and right axes).
Figure biplot_figure(const std::string& id, const std::string& title, const analysis::PcaResults& pca,
                     const std::vector<std::string>& point_labels,
                     const std::vector<double>& response_values, const std::string& response,
                     const std::string& unit);

/// A picture of the bed: the particles of a VTK snapshot in 3D (coloured by height), the
/// blade's triangles when given, and the vessel's outline.
Figure bed_figure(const std::string& id, const VtkPoints& particles, const VtkPoints* blade,
                  double vessel_diameter);

}  // namespace ft4dem::report
