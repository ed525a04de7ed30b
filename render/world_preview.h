// Builds the Scene that previews a world file: what an author checks before running it.
//
// Shows the solid geometry, floor patches tinted by friction, the true map's walls with
// ticks towards free space, its corners marked concave/convex (L-glyphs for right angles),
// the start pose, a metre grid, legend and scale bar.
#pragma once

#include "render/scene.h"
#include "worlds/world.h"

namespace irslam::render {

// Throws worlds::WorldError when the world's free space is not closed or the start pose is
// in solid (the true map is then undefined).
Scene MakeWorldPreview(const worlds::World& world);

}  // namespace irslam::render
