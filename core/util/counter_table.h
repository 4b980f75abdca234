// A counter declared once (pbrt's STAT_COUNTER idea): its name, its words in the texts a
// person reads, the member that holds it and what it counts. Each struct of counters lists
// its members in one table of these; summing, the stats JSON, the --pixel trace, the
// summary and the count AOVs all read that table.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ct {

template <class Counters>
struct Counter {
  const char* name;   // the stats JSON's key; a count AOV is "count." + name
  const char* label;  // the words of the --pixel trace and the summary
  uint64_t Counters::*member;
  const char* meaning;
};

// Adds each counter of `table` from `from` into `into`.
template <class Counters, size_t N>
void add_counters(Counters& into, const Counters& from, const Counter<Counters> (&table)[N]) {
  for (const Counter<Counters>& c : table) into.*c.member += from.*c.member;
}

}  // namespace ct
