#pragma once
// The space-time reservation grid (paper Sec. V), octree-backed: cells are OctoMap keys. Two cell
// stores are provided and measured in bench/ (docs/reservation-grid.md): a hash map keyed by
// OcTreeKey (OcTreeKey::KeyHash) and an OctoMap octree whose leaves hold the reservations.
#include <memory>
#include <unordered_map>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTreeBaseImpl.h>
#include <octomap/OcTreeDataNode.h>
#include <octomap/OcTreeKey.h>

#include "windres/grid/grid_spec.hpp"
#include "windres/grid/reservation.hpp"

namespace windres {

class HashCellStore {
 public:
  explicit HashCellStore(const GridSpec&) {}
  CellReservations& at(const octomap::OcTreeKey& k) { return cells_[k]; }
  const CellReservations* find(const octomap::OcTreeKey& k) const {
    auto it = cells_.find(k);
    return it == cells_.end() ? nullptr : &it->second;
  }
  std::size_t cell_count() const { return cells_.size(); }
  static const char* name() { return "hash(OcTreeKey)"; }

 private:
  std::unordered_map<octomap::OcTreeKey, CellReservations, octomap::OcTreeKey::KeyHash> cells_;
};

// Octree leaf carrying the reservations of its cell.
class ReservationNode : public octomap::OcTreeDataNode<CellReservations> {
 public:
  CellReservations& payload() { return value; }
  const CellReservations& payload() const { return value; }
};

// (OcTreeBase<NODE> itself does not compile as C++20: its constructor is spelled with a template-id.)
class ReservationOcTree : public octomap::OcTreeBaseImpl<ReservationNode, octomap::AbstractOcTree> {
 public:
  explicit ReservationOcTree(double resolution)
      : octomap::OcTreeBaseImpl<ReservationNode, octomap::AbstractOcTree>(resolution) {}
  ReservationOcTree* create() const override { return new ReservationOcTree(resolution); }
  std::string getTreeType() const override { return "ReservationOcTree"; }
  ReservationNode* touch(const octomap::OcTreeKey& key);  // find or create the leaf at full depth
};

class OctreeCellStore {
 public:
  explicit OctreeCellStore(const GridSpec& grid) : tree_(std::make_unique<ReservationOcTree>(grid.cell_size())) {}
  CellReservations& at(const octomap::OcTreeKey& k);
  const CellReservations* find(const octomap::OcTreeKey& k) const;
  std::size_t cell_count() const { return cells_; }
  static const char* name() { return "octree(OcTreeDataNode)"; }

 private:
  std::unique_ptr<ReservationOcTree> tree_;
  std::size_t cells_ = 0;
};

template <class Store>
class BasicReservationGrid {
 public:
  explicit BasicReservationGrid(const GridSpec& grid) : grid_(grid), store_(grid) {}
  const GridSpec& grid() const { return grid_; }

  // Reserve the tiles (cell, step) for step in [first, last] (all or none).
  ReservationResult reserve(const octomap::OcTreeKey& cell, std::int64_t first, std::int64_t last, std::int32_t drone,
                            ReservationKind kind, std::vector<ReservationResult>* all = nullptr,
                            bool keep_on_conflict = false) {
    return store_.at(cell).reserve(first, last, drone, kind, all, keep_on_conflict);
  }
  ReservationResult reserve_tile(const octomap::OcTreeKey& cell, std::int64_t step, std::int32_t drone,
                                 ReservationKind kind) {
    return reserve(cell, step, step, drone, kind);
  }
  const CellReservations* find(const octomap::OcTreeKey& cell) const { return store_.find(cell); }
  std::size_t cell_count() const { return store_.cell_count(); }
  static const char* backend() { return Store::name(); }

 private:
  GridSpec grid_;
  Store store_;
};

// The store chosen by measurement (docs/reservation-grid.md).
using ReservationGrid = BasicReservationGrid<HashCellStore>;
using OctreeReservationGrid = BasicReservationGrid<OctreeCellStore>;

}  // namespace windres
