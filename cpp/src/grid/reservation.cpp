#include "windres/grid/reservation.hpp"

#include <algorithm>
#include <tuple>

namespace windres {

ReservationStatus clash(ReservationKind requested, std::int32_t drone, const Reservation& r) {
  if (r.drone == drone) return ReservationStatus::Ok;  // a drone never blocks itself
  using K = ReservationKind;
  switch (requested) {
    case K::Exclusive:  // succeeds iff no other drone holds any reservation of the tile
      if (r.kind == K::WindRecord) return ReservationStatus::WindEntry;
      return ReservationStatus::Conflict;
    case K::NonExclusive:  // succeeds iff no other drone holds the tile exclusively
      return r.kind == K::Exclusive ? ReservationStatus::Conflict : ReservationStatus::Ok;
    case K::WindRecord:  // never blocks; another drone's safety tile inside it is a wind entry
      return r.kind == K::Exclusive ? ReservationStatus::WindEntry : ReservationStatus::Ok;
  }
  return ReservationStatus::Ok;
}

ReservationResult CellReservations::reserve(std::int64_t first, std::int64_t last, std::int32_t drone,
                                            ReservationKind kind, std::vector<ReservationResult>* all,
                                            bool keep_on_conflict) {
  ReservationResult worst;
  for (const Reservation& r : list_) {
    if (r.last < first || r.first > last) continue;
    const ReservationStatus s = clash(kind, drone, r);
    if (s == ReservationStatus::Ok) continue;
    ReservationResult res{s, r.drone, std::max(first, r.first), r.kind,
                          kind == ReservationKind::Exclusive ? drone : r.drone};
    if (all) all->push_back(res);
    if (s == ReservationStatus::Conflict) {
      if (worst.status != ReservationStatus::Conflict) worst = res;
      if (!all) break;
    } else if (worst.status == ReservationStatus::Ok) {
      worst = res;  // a wind entry
    }
  }
  if (worst.status != ReservationStatus::Conflict || keep_on_conflict)
    list_.push_back(Reservation{first, last, drone, kind});
  return worst;
}

}  // namespace windres

namespace windres {
bool CellReservations::operator==(const CellReservations& o) const {
  if (list_.size() != o.list_.size()) return false;
  for (std::size_t i = 0; i < list_.size(); ++i) {
    const auto& a = list_[i];
    const auto& b = o.list_[i];
    if (std::tie(a.first, a.last, a.drone, a.kind) != std::tie(b.first, b.last, b.drone, b.kind)) return false;
  }
  return true;
}
}  // namespace windres
