#include "windres/grid/reservation_grid.hpp"

namespace windres {

ReservationNode* ReservationOcTree::touch(const octomap::OcTreeKey& key) {
  if (root == nullptr) {
    root = new ReservationNode();
    ++tree_size;
  }
  ReservationNode* node = root;
  for (int depth = static_cast<int>(tree_depth) - 1; depth >= 0; --depth) {
    const unsigned idx = octomap::computeChildIdx(key, depth);
    if (!nodeChildExists(node, idx)) createNodeChild(node, idx);
    node = getNodeChild(node, idx);
  }
  return node;
}

CellReservations& OctreeCellStore::at(const octomap::OcTreeKey& k) {
  ReservationNode* leaf = tree_->search(k);
  if (leaf == nullptr) {
    leaf = tree_->touch(k);
    ++cells_;
  }
  return leaf->payload();
}

const CellReservations* OctreeCellStore::find(const octomap::OcTreeKey& k) const {
  const ReservationNode* leaf = tree_->search(k);
  return leaf ? &leaf->payload() : nullptr;
}

}  // namespace windres
