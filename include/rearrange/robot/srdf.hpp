#pragma once
/// @file
/// MoveIt's Semantic Robot Description Format (SRDF) as a planning description: an alternative to
/// the JSON planning file (robot/robot_setup.hpp), read by RobotSetup::load for a `.srdf` path,
/// and written from any RobotSetup by toSrdf() (`rearrange robot FILE --write-srdf OUT`).
///
/// The subset read:
/// @verbatim
///   <robot name="...">
///     <group name="arm_left">              the planning group: the one group with a chain
///       <chain base_link="base_link" tip_link="arm_left_tcp"/>
///       <joint name="arm_left_joint_1_s"/> optional: the group's joints, in order, all on
///       ...                                the chain (none: every movable chain joint)
///     </group>
///     <group name="..."> <joint name="..."/> ... </group>     other groups: joints held
///     <group_state name="home" group="arm_left">              the planning group's home
///       <joint name="..." value="..."/> ...
///     </group_state>
///     <group_state name="home" group="...">                   another group's fixed values
///     <disable_collisions link1="..." link2="..." reason="Adjacent"/> ...
///   </robot>
/// @endverbatim
/// A group's `<joint>` elements beside its `<chain>` name the joints that plan (the chain gives the
/// base and tip links); MoveIt would plan the union of both, so such a file is read here as
/// written by toSrdf(), not as MoveIt reads it. Joints in no "home" state are held at 0.
/// group_state elements of other names are read and ignored (MoveIt files name several), as are
/// virtual_joint, end_effector, passive_joint and link_sphere_approximation; any other element
/// (e.g. enable_collisions, a subgroup) is an Error(Schema) naming it. XML nested more than 100
/// deep or of more than 1 000 000 elements is an Error(Parse), found before the XML is parsed.
///
/// The SRDF names no URDF: RobotSetup::load takes the caller's, else the `.urdf` file with the
/// SRDF's stem beside it (sda10f.srdf -> sda10f.urdf).

#include <string>
#include <vector>

#include "rearrange/robot/robot_setup.hpp"

namespace rearrange::robot {

/// True when `path` ends in ".srdf": the planning description is an SRDF.
bool isSrdfPath(const std::string& path);

/// One `<disable_collisions>` entry: two links whose contact is never reported, and why. MoveIt's
/// reasons: "Adjacent" (joined by a joint), "Never" / "Always" (in collision in none / all of the
/// sampled configurations), "Default", "User" (listed by hand).
struct DisabledCollision {
  std::string link1, link2;
  std::string reason;
};

/// The SRDF text of `setup`: robot name from the URDF, the planning group (a chain from its base
/// to its tip link, with its joints listed unless they are exactly the chain's movable joints), a
/// group "<name>_fixed" of every other movable joint, a "home" state of each, and one
/// `<disable_collisions>` per entry of `disabled` (in the order given). Joint values are written
/// in the fewest digits that read back as the same doubles.
/// @throws Error(InvalidArgument, "setup") for a setup without model or group.
std::string toSrdf(const RobotSetup& setup, const std::vector<DisabledCollision>& disabled);

}  // namespace rearrange::robot
