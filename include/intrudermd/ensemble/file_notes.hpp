#pragma once
// run.json's "units" and "files": what the CSV files of a run directory hold beyond their
// column names (frames, windows, the lab centre-of-mass velocity of each field file). The CSV
// files themselves start with their header line, so that any CSV reader opens them as they are.
#include <vector>

#include "intrudermd/io/json_file.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/io/scene.hpp"

namespace imd {

Json run_units();
// One entry per CSV file name (seed_NNN.csv, ensemble.csv, seeds.csv, seed_NNN_field.csv); the
// field files' entry lists each seed's file with its time and lab COM velocity.
Json run_file_notes(const Scene& s, const std::vector<SeedResult>& results);

}  // namespace imd
