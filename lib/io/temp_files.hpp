// Temporary output names and their clean-up (docs/cli.md "Inputs and output").
//   OUT.h5.tmp.HOST.PID  (rank 0's host and pid under MPI)
// - The temporaries of this process are removed when it is ended by SIGINT, SIGTERM or SIGHUP.
// - SIGKILL leaves them behind: a later run writing the same output removes those whose HOST is
//   this host and whose PID is no longer alive (PIDs are reused; another host's run may still live).
#pragma once

#include <string>
#include <vector>

namespace fracfsi {

std::string temp_suffix_for_this_process();  // ".tmp.HOST.PID" (rank 0's, broadcast under MPI: collective)
// `path` without a trailing ".tmp.HOST.PID" (any host and pid): the final name of a temporary, for
// messages. Local (no communication), so a single rank may call it.
std::string final_output_name(const std::string& path);

// Register / unregister a temporary file for removal on SIGINT, SIGTERM, SIGHUP (installs the
// handlers on first use; the signal then ends the process as it would have).
void register_temp_file(const std::string& path);
void unregister_temp_file(const std::string& path);

// Removes the stale temporaries NAME.tmp.HOST.PID of each name in `names` (this host, dead PID).
// Returns the removed paths.
std::vector<std::string> remove_stale_temps(const std::vector<std::string>& names);

}  // namespace fracfsi
