#pragma once
// The structure files of a run's seeds (structure_recorder.hpp) merged over the seeds:
// msd_ensemble.csv and crystal_ensemble.csv, each column's mean and standard error over the seeds
// at every sample time that all the seeds have; and their entries in run.json's "files".
#include <string>
#include <vector>

#include "intrudermd/io/json_file.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/seed_result.hpp"

namespace imd {

// Writes the ensemble files of the structure files the scene asks for (none when [structure] is
// off), read from the seeds' seed_NNN_msd.csv and seed_NNN_crystal.csv in `dir`; a missing or
// malformed one is an IoError naming it.
void write_structure_ensemble(const Scene& s, const std::string& dir, const std::vector<SeedResult>& results);

// Adds the structure files' entries to run.json's "files" (`notes`), when the scene asks for them.
void add_structure_file_notes(Json& notes, const Scene& s, const std::vector<SeedResult>& results);

}  // namespace imd
