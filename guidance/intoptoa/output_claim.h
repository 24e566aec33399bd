// The plug-in's side of ofn_guidance_host::claim_output: every file INTOPTOA places under the
// host's output folder is claimed first, so a run killed after the file is in place leaves it
// listed in the run folder's manifest (and the next run there removes it).
#pragma once

#include <functional>
#include <string>

#include "core/atomic_file.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::intoptoa {

/// Claims the file `name` (relative to host->output_dir). Throws core::OutputError naming it if
/// the host refuses. Does nothing for a host without the service or without an output folder.
inline void claim_output(const ofn_guidance_host* host, const std::string& name) {
  if (!host || !host->claim_output || !host->output_dir || !*host->output_dir) return;
  if (host->claim_output(host->ctx, name.c_str()) != 0)
    throw core::OutputError("refusing to write " + std::string(host->output_dir) + "/" + name +
                            ": a file by that name exists and ofnsim did not write it there "
                            "(it is not in the run folder's .ofnsim-manifest.json), or the "
                            "manifest could not be written");
}

/// claim_output bound to `host`, for the logs that take a claim function.
inline std::function<void(const std::string&)> output_claimer(const ofn_guidance_host* host) {
  return [host](const std::string& name) { claim_output(host, name); };
}

}  // namespace ofn::intoptoa
