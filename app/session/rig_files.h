#pragma once
// Where a rig file named on the command line (or typed in the GUI) is found. A path that
// exists is used as given; otherwise a bare name ("thesis-arduino" or "thesis-arduino.json")
// is looked up among the rig files that come with the program: the installed ones
// (<prefix>/share/smasense/rigs, found from the executable's own location, so a relocated
// install or a DEB works) and, for a build tree, the source tree's resources/rigs.
#include <string>
#include <vector>

namespace sma::app {

// The folders searched for a bare rig name, in order (only those that exist).
std::vector<std::string> rigSearchDirs();

// The file spec names: spec itself when it exists or has a '/', else the first match in
// rigSearchDirs(); spec unchanged when nothing matches (the loader then names it as missing).
std::string resolveRigFile(const std::string& spec);

} // namespace sma::app
