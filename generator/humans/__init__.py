"""People: bodies, actions and their ground truth as plain Python (no Blender).

- spec.py     the scene's `actors:` section: validation, every random choice resolved
- body.py     body and clothing sampled from the seed
- mesh.py     the MakeHuman CC0 base mesh, macro targets, the game_engine rig's rest joints
- actions.py  actions as motion curves (one table of defaults and limits)
- pose.py     joint angles -> bone rotations, forward kinematics
- motion.py   a resolved actor's position, heading, pose and labels at time t
- regions.py  which face is skin, shirt, trousers, shoes, hair or headwear
- truth.py    per-person boxes, hands and visible fraction from geometry and the instance pass
Blender side: generator/blender/people.py.
"""
