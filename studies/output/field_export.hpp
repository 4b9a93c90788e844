#pragma once
// Fields for ParaView: XDMF documents over the fields of results files. A `toughness pd` results file
// gets one document (a temporal collection: its snapshots and the final state) referring to the file
// itself; the cases of a campaign are exported into a folder, one HDF5 file per case with the fields laid
// out as XDMF wants them and a document per grid: the bricks as quadrilateral outlines, the mortar
// interfaces as line cells, a peridynamic case's grid as points. Layout: docs/results.md.
#include <string>
#include <vector>

namespace toughness::studies {

/// The XDMF document's path for a results file: the same path with the extension .xdmf.
std::string xdmf_path_for(const std::string& results_path);

/// Writes the XDMF document of a `toughness pd` results file that holds fields.
void write_pd_xdmf(const std::string& results_path, const std::string& xdmf_path);

/// Exports the fields of a campaign's cases (all with stored fields, or those named by id or row index)
/// into outdir; returns the XDMF documents written. Throws std::runtime_error naming what is wrong.
std::vector<std::string> export_campaign_fields(const std::string& results_path, const std::string& outdir,
                                                const std::vector<std::string>& cases);

}  // namespace toughness::studies
