#pragma once
// Reservations of one cell (paper Sec. V): exclusive reservations (safety tiles), non-exclusive
// reservations (wind tiles under full compatibility) and wind records (wind tiles under partial
// compatibility: they never block, but an exclusive reservation inside one is a wind entry).
// A reservation covers a run of consecutive steps; semantically it reserves every tile of the run.
#include <cstdint>
#include <vector>

namespace windres {

enum class ReservationKind : std::uint8_t { Exclusive = 0, NonExclusive = 1, WindRecord = 2 };
enum class ReservationStatus : std::uint8_t { Ok = 0, Conflict = 1, WindEntry = 2 };

struct Reservation {
  std::int64_t first = 0;
  std::int64_t last = 0;
  std::int32_t drone = -1;
  ReservationKind kind = ReservationKind::Exclusive;
};

struct ReservationResult {
  ReservationStatus status = ReservationStatus::Ok;
  std::int32_t other = -1;          // the drone whose reservation conflicts / whose wind is entered
  std::int64_t step = 0;            // first step of the clash
  ReservationKind other_kind = ReservationKind::Exclusive;
  std::int32_t entering = -1;       // for wind entries: the drone whose safety tile is in the wind
};

// What happens when `kind` is requested by `drone` against an existing reservation `r` that
// overlaps it in time (the reservation semantics of docs/architecture.md section 2).
ReservationStatus clash(ReservationKind requested, std::int32_t drone, const Reservation& r);

class CellReservations {
 public:
  // Check a request against every reservation of the cell; the worst outcome wins (Conflict over
  // WindEntry over Ok). With `all`, every clash is appended. On Ok/WindEntry the request is stored;
  // on Conflict only with keep_on_conflict (validation records everything to report every pair).
  ReservationResult reserve(std::int64_t first, std::int64_t last, std::int32_t drone, ReservationKind kind,
                            std::vector<ReservationResult>* all = nullptr, bool keep_on_conflict = false);
  const std::vector<Reservation>& reservations() const { return list_; }
  bool operator==(const CellReservations& o) const;

 private:
  std::vector<Reservation> list_;
};

}  // namespace windres
