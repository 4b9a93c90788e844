#pragma once
// A case and its result as bytes, for sending between processes (the MPI task farm, campaign/farm.hpp).
// MessagePack through nlohmann::json: every double goes over bit for bit (NaN payloads and the sign of
// zero included), so a result solved in another process is stored exactly as one solved here.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/case_result.hpp"
#include "campaign/manifest.hpp"

namespace toughness::studies {

using Bytes = std::vector<std::uint8_t>;

/// The message could not be decoded (truncated, or not what encode wrote).
class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A case to solve elsewhere: its index, id and parameters (what a case function reads), and `tag`, a
/// number the sender gets back with the result.
Bytes encode_case(const CaseSpec& c, std::uint64_t tag);
CaseSpec decode_case(const Bytes& bytes, std::uint64_t& tag);

/// A solved case with everything the result store writes, the tag of its request, and the seconds the
/// solve took where it ran (for the farm's overhead).
Bytes encode_result(const CaseResult& r, std::uint64_t tag, double solve_seconds);
CaseResult decode_result(const Bytes& bytes, std::uint64_t& tag, double& solve_seconds);

}  // namespace toughness::studies
