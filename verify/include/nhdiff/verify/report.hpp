#pragma once
#include <string>
#include <vector>

#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

struct RunRecord {
  const Claim* claim;
  Result result;
};

/// Markdown ledger: id → statement → where checked → verdict.
std::string render_ledger(const std::vector<RunRecord>& runs, std::uint64_t seed, bool quick);
/// Markdown errata: printed / correct / evidence, per corrected claim.
std::string render_errata(const Registry& reg);

}  // namespace nhdiff::verify
