// A synthetic Scene that uses every layer the renderer draws (tests, benchmark, docs).
//
// The world is the SPEC §7 L-shaped room (centre lines (0,0)–(5,0)–(5,3)–(3,3)–(3,5)–(0,5),
// walls 0.10 m thick) with a box obstacle and a wet floor patch, built by hand so it needs
// no world loader. The robot, beams, trajectories and estimates are made-up but plausible
// numbers: a picture of what a run frame looks like, not a simulation result.
#pragma once

#include "render/scene.h"

namespace irslam::render {

// Half the demo room's wall thickness, metres.
inline constexpr double kDemoHalfWall = 0.05;

// `frame` in [0, 1] moves the robot along its loop (0 = start); the full overlay is drawn.
Scene MakeDemoScene(double frame = 0.6);

}  // namespace irslam::render
