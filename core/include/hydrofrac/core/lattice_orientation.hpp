// Which way the triangular lattice lies in the box (SPEC.md section 2): shared by the
// lattice builder and the scene file's [lattice] orientation key.
#pragma once

namespace hf {

// rows:    horizontal rows a*sqrt(3)/2 apart, odd rows shifted by a/2; bonds at 0 and +-60 deg
//          (the paper's lattice; a straight crack between two rows is horizontal).
// columns: the same lattice turned by 90 deg: vertical columns a*sqrt(3)/2 apart, odd columns
//          shifted up by a/2; bonds at 90 and +-30 deg (a straight crack between two columns
//          is vertical).
enum class LatticeOrientation { rows, columns };

}  // namespace hf
