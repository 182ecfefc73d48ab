"""Directive builders for the position-based input modalities, and test inputs for them.

    vr(head, left_hand, right_hand, fps)           VR headset + controllers, (T, 7) each
    load_vr_stream(path) -> VRStream               a recorded JSON-lines stream, at 30 Hz
    vr_stream(path)                                vr(*load_vr_stream(path)), labelled with the file
    keypoints(positions, visible, joint_order, fps) 3D keypoints from a video pose estimator
    kinematic_motion(file)                         a text-to-motion .npy (HumanML3D 22 joints)
    joystick_from_gamepad()                        a gamepad via pygame (optional)
    synthesize_vr_stream / synthesize_keypoints / synthesize_humanml3d: those inputs from our clips

Formats and mapping tables: docs/directives.md.
"""
from mhc_core.directives.modalities.gamepad import (directive_heading, gamepad_to_joystick,  # noqa: F401
                                                    joystick_from_gamepad)
from mhc_core.directives.modalities.keypoints import COCO17, H36M17, JOINT_ORDERS, MHC17, keypoints  # noqa: F401
from mhc_core.directives.modalities.kinematic import SMPL22, kinematic_motion, load_humanml3d  # noqa: F401
from mhc_core.directives.modalities.synthetic import (Keypoints, humanml3d_joints, synthesize_humanml3d,  # noqa: F401
                                                      synthesize_keypoints, synthesize_vr_stream)
from mhc_core.directives.modalities.vr import VRStream, load_vr_stream, vr, vr_stream  # noqa: F401
