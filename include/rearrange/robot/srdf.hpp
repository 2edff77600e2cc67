#pragma once
/// @file
/// MoveIt's Semantic Robot Description Format (SRDF) as a planning description: an alternative to
/// the JSON planning file (robot/robot_setup.hpp), read by RobotSetup::load for a `.srdf` path,
/// and written from any RobotSetup by toSrdf() (`rearrange robot FILE --write-srdf OUT`).
///
/// Every element MoveIt's setup assistant writes is read:
/// @verbatim
///   <robot name="...">
///     <virtual_joint name="..." type="fixed" parent_frame="world" child_link="base_link"/>
///     <group name="arm">                      a group: the union of its members' joints
///       <chain base_link="..." tip_link="..."/>   the joints from base to tip
///       <joint name="..."/>                       a joint
///       <link name="..."/>                        the link's parent joint
///       <group name="..."/>                       a subgroup's joints (recursively)
///     </group>
///     <group_state name="ready" group="arm"> <joint name="..." value="..."/> ... </group_state>
///     <end_effector name="..." parent_link="..." group="hand" parent_group="arm"/>
///     <passive_joint name="..."/>
///     <disable_collisions link1="..." link2="..." reason="Adjacent"/>
///     <enable_collisions link1="..." link2="..."/>
///   </robot>
/// @endverbatim
/// - **The planning group** is the one the caller names (a scene's robot "group"), else the one
///   group with a `<chain>` of its own. It plans its movable joints that are not mimic joints, in
///   chain order; a passive joint in it is an error (a planned joint is driven). Its base and tip
///   are its chain's (of it or its subgroups) when it has exactly one; otherwise the URDF's root
///   and the child link of its deepest joint, every other joint on the way there. Its joints are
///   one stretch of that chain: a movable joint between two of them that it leaves out (a group
///   of links that are not joined) is an error. One exception keeps the files toSrdf() writes: a
///   group of one chain and joint elements only plans the joints listed, in their order (MoveIt
///   would plan the union).
/// - **A group** holds something (links, joints, a chain or subgroups) and at most one chain.
/// - **The tip** (where grasps are) is, in order: the caller's TCP frame (a scene's robot "tcp");
///   the parent_link of the end effector whose parent_group is the planning group; the chain's
///   tip.
/// - **Home** is the planning group's group_state named as the caller says (a scene's robot
///   "home": "ready"), "home" by default. Its values for joints outside the group are held too.
///   Home joint values given instead (a scene's robot "home": [...]) need no state.
/// - **Other joints** are held at the values of the states the caller chooses for other groups
///   (a scene's robot "states": {"hand": "open"}), else of each other group's state of the
///   home's name if it has one, else at 0; a state's values for planning joints are not used,
///   and a state chosen for the planning group itself is an error (its start is the home).
///   Two chosen states that give a joint different values are an error. A mimic joint's value
///   sets its master's (RobotModel::configuration()).
/// - **Allowed collisions** are the disable_collisions pairs; an enable_collisions pair takes one
///   back (in either order).
/// - The **virtual joint** places the robot in the world: W is the URDF's root whatever its type
///   (the planner moves no base), so only its type (fixed, floating or planar) and its child link
///   are checked.
/// - An **end effector** has a name of its own; its group and parent group (left out, or not
///   empty) are groups of the file, the parent group neither its group nor one holding it as a
///   subgroup; its group is not the planning group; its parent link is a link of the URDF (it
///   may lie in its own group, as in Universal Robots' MoveIt configurations). A passive joint
///   is a joint of the URDF.
/// - **Ignored**: link_sphere_approximation and joint_property (MoveIt 2's joint weights), and
///   the end effectors' own groups (a hand is held at its state). Any other element (e.g.
///   disable_default_collisions) is an Error(Schema) naming it and its line.
///
/// Every group is resolved against the URDF, planned or not: an unknown link or joint is an
/// Error(UnknownName), a subgroup cycle an Error(Schema) naming the line and the cycle. XML nested
/// more than 100 deep or of more than 1 000 000 elements is an Error(Parse), found before the XML
/// is parsed.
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
