# A project of one's own, outside irslam's source tree, built against the installed package:
#   cmake --install build --prefix $HOME/irslam            # in irslam's tree
#   cmake -S examples/out_of_tree -B /tmp/my_build -DCMAKE_PREFIX_PATH=$HOME/irslam
#   cmake --build /tmp/my_build && /tmp/my_build/score_world $HOME/irslam/share/irslam/worlds/l_room.json out.png
# (tests/apps/install_package_test.sh does exactly this from a copy in a temporary folder).
cmake_minimum_required(VERSION 3.25)
project(irslam_out_of_tree LANGUAGES CXX)

find_package(irslam 0.1 REQUIRED)

add_executable(score_world score_world.cc)
target_link_libraries(score_world PRIVATE irslam::app)
