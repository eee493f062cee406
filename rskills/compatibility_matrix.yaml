# The expected verdict of every in-tree skill on every rsim embodiment, written by hand from the
# manifests and robot files (not a snapshot of the checker's output). `rsim check --all` and
# tests/eval/matrix_test.cc compare the checker against it.
#
# Each skill lists the embodiments it is compatible with; every other embodiment is expected to
# be incompatible for at least the reasons in `default_reasons` (the failing checks' subjects),
# plus any listed under `reasons` for that embodiment.
act-aloha:
  compatible: [aloha]
  default_reasons: [embodiment, sensor observation.images.top, action_contract]  # 14-D, top camera
act-aloha-insertion:
  compatible: [aloha]
  default_reasons: [embodiment, sensor observation.images.top, action_contract]
act-aloha-gym:  # the same contract as act-aloha, trained on gym-aloha's scene
  compatible: [aloha]
  default_reasons: [embodiment, sensor observation.images.top, action_contract]
scripted-aloha-transfer-cube:
  compatible: [aloha]
  default_reasons: [embodiment]  # no camera, no action contract: only the tag rules it out
scripted-aloha-insertion:
  compatible: [aloha]
  default_reasons: [embodiment]
diffusion-pusht:
  compatible: [pusht]
  # n_dof 2 is declared: every other joint-position group is wider; only PushT keys observation.image
  default_reasons: [embodiment, sensor observation.image, "actuators_required[0]", action_contract]
smolvla-base:
  compatible: [so100_follower]
  default_reasons: [embodiment]
  reasons:
    aloha: [sensor observation.images.camera1, action_contract]       # top/angle/wrist keys; 14-D
    franka_panda: [action_contract]                                  # 7 arm DoF, not 6
    pusht: [sensor observation.images.camera1, action_contract]
    widowx: [sensor observation.images.camera2]                      # one third-person camera
# The LIBERO skills bind franka_panda's cartesian_delta group and its gripper group (7-D). Arms
# with a cartesian group but no gripper group fail on the gripper; arms with neither on both.
smolvla-libero:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons: &libero_reasons
    aloha: [sensor observation.images.camera1, "actuators_required[0] cartesian_delta",
            "actuators_required[1] gripper_position", action_contract]
    so100_follower: ["actuators_required[0] cartesian_delta",      # joints only
                     "actuators_required[1] gripper_position", action_contract]
    pusht: [sensor observation.images.camera1, "actuators_required[0] cartesian_delta",
            "actuators_required[1] gripper_position", action_contract]
    sawyer: ["actuators_required[1] gripper_position", action_contract]  # cartesian, no gripper
    ur5e: ["actuators_required[1] gripper_position", action_contract]
    ur10e: ["actuators_required[1] gripper_position", action_contract]
    widowx: [sensor observation.images.camera2]  # cartesian and gripper, one third-person camera
pi05-libero-nf4:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons: *libero_reasons
xvla-libero:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons: *libero_reasons
# Meta-World's 4-D action binds the Sawyer of Meta-World's own scenes
# (embodiments/sawyer/metaworld_robot.yaml, `rsim check --embodiment sawyer --task
# reach_metaworld`), not rsim's joint-position Sawyer, whose cartesian group is 6-D in the base
# frame and whose gripper group does not exist: compatible with no embodiment's own robot file.
smolvla-metaworld:
  compatible: []
  # Every embodiment's own robot lacks a 3-D world-frame delta; the tag rules out all but sawyer.
  default_reasons: ["actuators_required[0] cartesian_delta"]
  reasons:
    aloha: [embodiment, sensor observation.images.camera1, "actuators_required[1] gripper_position"]
    pusht: [embodiment, sensor observation.images.camera1]
    sawyer: ["actuators_required[1] gripper_position", action_contract]
scripted-sawyer-metaworld:
  compatible: []
  default_reasons: ["actuators_required[0] cartesian_delta"]
  reasons:
    sawyer: ["actuators_required[1] gripper_position"]
# rsim's scripted experts as skills, one per task: the tag alone rules out the other embodiments,
# and a skill that binds a gripper_position group also fails where the robot offers none.
scripted-franka-panda-pick-place:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons: &no_gripper_group
    aloha: ["actuators_required[1] gripper_position"]     # one 14-D joint group, grippers inside
    pusht: ["actuators_required[1] gripper_position"]
    sawyer: ["actuators_required[1] gripper_position"]
    so100_follower: ["actuators_required[1] gripper_position"]  # the jaw is a joint
    ur10e: ["actuators_required[1] gripper_position"]     # a pusher, no gripper
    ur5e: ["actuators_required[1] gripper_position"]
scripted-google-robot-pick-can:
  compatible: [google_robot]
  default_reasons: [embodiment]
  reasons: *no_gripper_group
scripted-widowx-put-on-towel:
  compatible: [widowx]
  default_reasons: [embodiment]
  reasons: *no_gripper_group
scripted-sawyer-push:
  compatible: [sawyer]
  default_reasons: [embodiment]
scripted-so100-follower-pick-lift:
  compatible: [so100_follower]
  default_reasons: [embodiment]
scripted-ur5e-push-to-target:
  compatible: [ur5e]
  default_reasons: [embodiment]
scripted-ur10e-push-to-target:
  compatible: [ur10e]
  default_reasons: [embodiment]
# The same experts through each arm's cartesian_delta group (and its gripper group where the
# task grips): robots without a cartesian group fail on it, arms without a gripper group on that.
scripted-franka-panda-pick-place-cartesian:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons: &cartesian_and_gripper
    aloha: ["actuators_required[0] cartesian_delta", "actuators_required[1] gripper_position"]
    pusht: ["actuators_required[0] cartesian_delta", "actuators_required[1] gripper_position"]
    so100_follower: ["actuators_required[0] cartesian_delta",
                     "actuators_required[1] gripper_position"]
    sawyer: ["actuators_required[1] gripper_position"]
    ur10e: ["actuators_required[1] gripper_position"]
    ur5e: ["actuators_required[1] gripper_position"]
scripted-google-robot-pick-can-cartesian:
  compatible: [google_robot]
  default_reasons: [embodiment]
  reasons: *cartesian_and_gripper
scripted-widowx-put-on-towel-cartesian:
  compatible: [widowx]
  default_reasons: [embodiment]
  reasons: *cartesian_and_gripper
scripted-sawyer-push-cartesian:
  compatible: [sawyer]
  default_reasons: [embodiment]
  reasons: &cartesian_only
    aloha: ["actuators_required[0] cartesian_delta"]
    pusht: ["actuators_required[0] cartesian_delta"]
    so100_follower: ["actuators_required[0] cartesian_delta"]
scripted-ur5e-push-to-target-cartesian:
  compatible: [ur5e]
  default_reasons: [embodiment]
  reasons: *cartesian_only
scripted-ur10e-push-to-target-cartesian:
  compatible: [ur10e]
  default_reasons: [embodiment]
  reasons: *cartesian_only
