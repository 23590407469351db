#pragma once
// The cloud's tidy tables (docs/outputs.md): seed_NNN_cloud.csv, one row per method and cell with
// the fields of that seed's sums and their sample count; ensemble_cloud.csv, the same cells with
// each field's mean and standard error over the seeds.
#include <string>
#include <vector>

#include "intrudermd/analysis/cloud_fields.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/seed_result.hpp"

namespace imd {

// The grid the scene's [cloud] keys give.
CloudGrid cloud_grid(const Scene& s);
// A seed's sums on the scene's grid (an InputError when they do not fit it).
CloudSums cloud_sums(const Scene& s, const CloudRecord& r);
// The CSV texts (header first).
std::string cloud_seed_csv(const Scene& s, const CloudSums& sums);
std::string cloud_ensemble_csv(const Scene& s, const std::vector<CloudSums>& seeds);

}  // namespace imd
