# The robot stack's choices for a world that is not its map (issue #19), over the defaults.
# Each is off by default because it changes clean runs a little (clean outputs stay as they
# were); with --world realistic they are measured together:
#   marblebot eval mission --world realistic --config config/robust.yaml ...
mission:
  # An unexplained return within the robot's radius + 0.1 m of its heading line engages
  # avoidance, not only one in the centre sector: boxes and people met at a slant.
  avoidance_corridor_margin_m: 0.1
  # The speed is held to what stops the robot 0.45 m short of touching the nearest unexplained
  # return in that corridor (where avoidance takes over): at cruise speed avoidance engaged
  # 0.2 s before a person walking head-on reached the robot (office_5 seed 3 drove into one).
  slow_for_unexplained_m: 0.45
  # A lone spurious lidar return does not engage avoidance: a neighbouring beam must back it.
  avoidance_min_beams: 2
  # A turn on the spot is left as the path follower commands it: turning in place touches
  # nothing new, and avoidance engaging on what stands beside the robot held it turning to and
  # fro for the rest of a run.
  avoidance_on_spot_turns: false
  # A mapped marble whose lidar returns are not a circle of its radius on 10 scans in a row is
  # dropped from the marble map: a red box the detector took for a marble (the avoidance gate
  # and the blocked passages no longer mask it, and it is not fetched).
  reject_unround_marbles: true
  # Avoidance masks only the marble being fetched and the pending marbles whose returns were
  # round on some scan: a red box taken for a marble and not judged yet is avoided like any
  # obstacle. With the follower below, the runs whose localization was lost after driving into
  # one masked (office_2 seed 2, office_4 seed 1, office_7 seed 5) kept it.
  mask_only_round_marbles: true
  # Round means a close fit (RMS within 2 cm) on two scans and on more scans than not round: a red
  # box or a 0.35 m red drum fits a circle of the marble's radius now and then, loosely or from
  # one side, and one such scan masked it (office_4 seed 1 and office_5 seed 5 drove into them).
  # Replayed on the verdicts of 8 realistic runs, 158 of 158 true marbles were judged round so,
  # none of 13 false ones. A close fit of a radius off the marble's to an arc under 0.45 m is then
  # no verdict (a true marble's short arc fits 0.3 m now and then); a loose one is still unround.
  round_fit_max_rms_m: 0.02
  # A scan also says "not a marble" when no marble could stand within 0.5 m of the mapped place
  # (the map's position error): every such place has lidar beams through it. A red cylinder
  # smaller than a marble shows too short an arc for the circle check, and is often mapped when
  # the robot is already within 0.8 m of it, where that check does not look: office_3 seed 4
  # fetched two, 0.15 and 0.22 m in radius.
  see_through_search_m: 0.5
  # The marble being fetched is avoided like any obstacle once its returns were not round on
  # two scans and on more scans than closely round: office_4 seed 1 drove into a red drum it was
  # fetching as a marble (with this, no collision there, nor in office_5 seeds 1 and 2).
  unmask_doubted_goal: true
  # Within 1.2 m of the marble being fetched (0.45 m before the robot would touch a marble), it
  # is masked only if its returns were judged round: office_6 seed 4 drove into a red box it
  # fetched as a marble that no scan had doubted twice.
  goal_round_proof_within_m: 1.2
  # The blocked-passage check spares only the marbles avoidance masks: office_6 seed 2 stood
  # 65 s before a red box taken for a marble (not judged round) in its way, never marked
  # blocked because it was a pending marble, then touched it.
  blocked_spare_masked_only: true
  # A leg that cannot keep the wide clearance everywhere (one narrow door on the way) still keeps
  # toward it wherever the map allows: a metre at the bare clearance costs 3 m, so paths take the
  # middle of doors and round corners wide instead of grazing them at robot radius + 0.05 m.
  clearance_cost_weight: 2.0
  # A leg the 0.1 m lattice finds no path for is searched again on a 0.05 m one: with a closed
  # door marked, office_7 seed 2's way round into a wing passed a door 0.354 m from the robot's
  # centre to the jambs, 0.054 m over the clearance, which fell between the coarse lattice's
  # nodes; the wing was given up (16 of 20 marbles; with this, 20).
  fine_lattice_cell_m: 0.05
  # The map's doorways within lidar range are judged on every scan from the beams through them:
  # one whose beams end at it on 10 scans (a closed door) is marked blocked wherever the robot
  # is, not only when the path ahead runs into it. office_9 (seeds 1-5): 60 of 75 closed doors
  # found instead of 55, no collision (2), median sim time 7197 s (7711 s).
  watch_doorways: true
  # When the robot is stuck, the unexplained returns within 1 m of its hull are marked blocked
  # before it backs off, so the new leg keeps clear of them: office_9 seed 1 stood 0.87 m from a
  # red cylinder beside its path for 5000 s (77 back-offs, 18 marbles; with this 12 and 20).
  mark_when_stuck: true
control:
  # A corner the robot turns on the spot (more than turn_in_place_rad) is approached at
  # corner_speed_m_s, not at the 0.7 m/s the linear rule allows at 33 deg: the stop carried it
  # past the vertex into the jamb of the door it was turning into. And pure pursuit aims as if
  # the look-ahead point were at least 0.3 m away: a corner vertex held a few centimetres ahead
  # asked for the largest turn rate, and the robot swerved 0.1 m off its path into desks and
  # unmapped boxes the path passed at its clearance.
  slow_for_spot_turns: true
  min_pursuit_chord_m: 0.3
  # Where the path leaves less than 0.2 m beside the robot (a 0.75-0.85 m door), a corner of
  # more than 0.2 rad is turned on the spot: pure pursuit rounds a corner held at its vertex
  # outside the path, and a 22 degree one 0.3 m before a 0.75 m door swung the robot 0.11 m out
  # into the jamb (office_3 seed 1). A turn over the look-ahead window is its largest heading
  # change, not the net one: a jog sideways into a door (27 and 24 degrees the other way 0.45 m
  # apart) netted out to a straight and was taken at cruise speed into the jamb (office_2 seeds
  # 2 and 3). And the turn at the vertex held ahead is measured from the direction the robot
  # comes to it in: off its path at a slant it has more to turn than the path (office_1 seed 4).
  narrow_room_m: 0.2
  turn_window_peak: true
  held_turn_from_heading: true
vision:
  # Detections whose shape and footing do not fit a marble on the floor are dropped
  # (distractors: red boxes and cylinders).
  check_shape_and_ground: true
localization:
  # Relocalization judges the fit among the beams that do not end short of the map (unmapped
  # obstacles) against 80%, not 50%: a pose in a look-alike room 10-30 m off leaves 60-80% of
  # them fitting, the true pose 85% or more in 110 realistic wander runs. The fit is poor
  # below 70% of all beams (60% left a wrong global start on office_5 that fitted 60-78%: seeds 2
  # and 7); more than a tenth of the beams beyond the map's walls makes every beam count; and an
  # update that fits takes one off the streak rather than ending it.
  relocalize_fraction: 0.7
  relocalize_map_fraction: 0.8
  relocalize_long_share: 0.1
  relocalize_streak_leak: 1
  # A pose tracked from a given start needs 15 poor-fit updates in a row, not 10: with the
  # wander below it drove through a crowd of unmapped obstacles on bigworld (tracking seed 5)
  # where the true pose fitted poorly for 4 s, and the search put it 52 m away for 2.5 s. After
  # a global start 10 stay: a look-alike place must be left within 30 s (office_5 seed 7).
  relocalize_known_start_updates: 15
  # A relocalization also scores 200,000 poses within 1.5 m and 30 degrees of the current
  # particles: a robot that slipped against an obstacle is most likely near where it thought.
  relocalize_local_candidates: 200000
wander:
  # A lone lidar return (the realistic lidar's spurious short ones, 1% of beams) does not stop
  # the wander: a neighbouring beam must back it. Without it a global start on office_5 spent
  # 59-93% of its first 60 s turning on the spot and drove 0.7-7.7 m, too little to leave a
  # look-alike room (eval localization, and `run --route none`; the mission does not wander).
  min_beams: 2
