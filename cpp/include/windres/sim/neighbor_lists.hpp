#pragma once
// The candidate lists of grid mode (Verlet lists): built from the column grid with a skin, and
// reused until some drone may have used the skin up. For every receiver the sources whose jet may
// push it and those whose wind shape may hold it; for every part of the grid the pairs that may
// come closer than the separation radius. The lists are built in parts (a range of receivers, a
// range of grid cells) that can be built and read independently; the shared part of a build (the
// grid, every source's reach) comes first.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/drift.hpp"
#include "windres/sim/drone_params.hpp"
#include "windres/sim/neighbor_grid.hpp"
#include "windres/sim/step_settings.hpp"
#include "windres/sim/swarm_state.hpp"

namespace windres::sim {

// The sources that may reach receivers [begin, begin + k): for the k-th, jet_sources[jet_begin[k]
// .. jet_begin[k + 1]) and shape_sources[shape_begin[k] .. shape_begin[k + 1]), in index order
// (the order in which its wind is summed).
struct ReceiverLists {
  int begin = 0;
  std::vector<int> jet_begin, jet_sources, shape_begin, shape_sources;
};

// A pair that may come within the separation radius before the next build, with its distance at
// the build.
struct NearPair {
  int i, j;
  double built_distance;
};

// The near pairs of one part of the grid; the first `live` of them may pass the pair cut before
// the next build.
struct NearPairs {
  std::vector<NearPair> pairs;
  std::size_t live = 0;
};

class NeighborLists {
 public:
  NeighborLists(const StepSettings& settings, const DownwashModel& model, const DroneParams& drone);

  // Whether a step rebuilds, `drift` since the last build: when the skin may be used up, i.e.
  // twice the largest displacement (per axis) plus the reach boxes' shift from the largest
  // velocity change could exceed it (a swarm of none rebuilds every step). The first step always
  // builds. A function of the drift alone: every member of a team can ask at once.
  bool needs_rebuild(const Drift& drift) const;
  // A build at `state`, the new reference of the drift: its shared part, the grid and its cuts
  // into `parts` cell ranges of about equal drone counts, every source's reach and their union.
  void build_shared(const SwarmState& state, int parts);
  // The lists of receivers [begin, end), and the near pairs of cell range `part`.
  void build_receivers(const SwarmState& state, int begin, int end, ReceiverLists& out) const;
  void build_pairs(const SwarmState& state, int part, double min_separation, NearPairs& out) const;

  // Listed pairs that were farther apart at the build than this have no effect on a step's pair
  // metrics, given the smallest separation booked before it (or a larger value) and the `drift`
  // since the build (null: the step rebuilds).
  double pair_cut(double min_separation, const Drift* drift) const;
  // The state of the last build, against which the drift is measured.
  const SwarmState& reference() const { return built_; }
  long builds() const { return builds_; }

 private:
  // The boxes, relative to a source, outside which it neither pushes nor has in its wind buffer:
  // the jet's slab boxes (tighter than one box: the far wake trails far behind a moving drone, the
  // near jet does not; outside them the jet is slower than the cutoff, where air_z is exactly
  // zero), the scaled wind shape's box, and their union.
  struct SourceReach {
    Eigen::Vector3d blo[DownwashModel::kSlabs], bhi[DownwashModel::kSlabs];
    Eigen::Vector3d slo, shi, ulo, uhi;
  };
  void source_reach(const Eigen::Vector3d& velocity, SourceReach& s) const;
  bool near_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& d) const {
    return ((d - hi).array() <= s_.skin).all() && ((lo - d).array() <= s_.skin).all();
  }

  const StepSettings& s_;
  const DownwashModel& model_;
  const DroneParams& drone_;
  ColumnGrid grid_;
  std::vector<int> bounds_;  // cell ranges of the parts
  std::vector<SourceReach> reach_;
  Eigen::Vector3d reach_lo_ = Eigen::Vector3d::Zero(), reach_hi_ = Eigen::Vector3d::Zero();  // their union
  SwarmState built_;
  long builds_ = 0;
};

}  // namespace windres::sim
