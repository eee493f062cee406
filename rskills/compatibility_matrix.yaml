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
smolvla-libero:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons:
    aloha: [sensor observation.images.camera1, action_contract]
    so100_follower: [action_contract]                                # 6 DoF, not 7
    pusht: [sensor observation.images.camera1, action_contract]
pi05-libero-nf4:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons:
    aloha: [sensor observation.images.camera1, action_contract]
    so100_follower: [action_contract]
xvla-libero:
  compatible: [franka_panda]
  default_reasons: [embodiment]
  reasons:
    aloha: [sensor observation.images.camera1, action_contract]
    so100_follower: [action_contract]
smolvla-metaworld:
  compatible: [sawyer]
  default_reasons: [embodiment]  # no action contract (see its manifest); camera1 exists widely
  reasons:
    aloha: [sensor observation.images.camera1]
    pusht: [sensor observation.images.camera1]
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
