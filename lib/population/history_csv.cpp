#include "population/history_csv.hpp"

#include <charconv>
#include <cstdint>

namespace shearagg {

const char* const kHistoryCsvHeader =
    "event_index,events_done,time_s,gammadot_t,n_aggregates,delta_v_m3,mean_size,d32_m,d32_a,"
    "monomer_fraction,dimer_fraction,n_doublings,outcome";

namespace {
void put(std::string& s, double v) {
  char buf[64];
  s.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  s += ',';
}
void put(std::string& s, std::int64_t v) {
  s += std::to_string(v);
  s += ',';
}
}  // namespace

std::string history_csv(const Population& p) {
  std::string s = kHistoryCsvHeader;
  s += '\n';
  for (const HistoryRow& r : p.history) {
    put(s, r.event_index);
    put(s, r.event_index + 1);      // events done
    put(s, r.time * p.units.time);  // s
    put(s, r.time);                 // gammadot t (internal time)
    put(s, r.n_aggregates);
    put(s, r.delta_v * p.units.volume());
    put(s, r.mean_size);
    put(s, r.d32 * p.units.length);  // m
    put(s, r.d32);                   // units of a
    put(s, r.monomer_fraction);
    put(s, r.dimer_fraction);
    put(s, r.n_doublings);
    s += r.outcome;
    s += '\n';
  }
  return s;
}

}  // namespace shearagg
