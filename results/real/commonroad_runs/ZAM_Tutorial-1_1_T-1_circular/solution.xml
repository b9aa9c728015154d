<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tentacles; provenance: {"build_type":"Release","compiler":"GNU 12.2.0","config":{"bins":{"speed_max":15.0,"speed_step":0.5,"steer_step":0.02},"controller":{"K":2.0,"lambda":2.0,"law":"ii","lookahead_min":3.0,"lookahead_time":0.8,"path_frame":"velocity","period":0.01,"preview_time":1.0},"engine":"fast","family":"circular","fan":{"L0":5.0,"circular_dc_factor":2.0,"collision_distance_min":2.0,"comfort_decel_max":1.5,"count":41,"dc_scale":1.0,"lateral_accel_max":3.0,"lc_scale":1.0,"low_speed_length":2.0,"speed_max":30.0,"steer_max":1.066,"t0":7.0,"vehicle_width":1.61,"vh_base_length":8.0,"vh_count":81,"vh_length_gain":33.5,"vh_radius_ratio":1.15,"vh_speed_end":10.0,"vh_speed_sets":16,"vh_speed_start":0.25,"wheelbase":2.5789128,"zone":"own"},"frenet":{"k_jerk":0.1,"k_lat":1.0,"k_lon":1.0,"k_offset":1.0,"k_speed":1.0,"k_time":0.1,"low_speed":3.0,"margin":0.3,"max_offset":3.5,"offsets":15,"sample_step":0.1,"speeds":7,"t_max":5.0,"t_min":2.0,"times":4},"idm_lane":{"accel_max":1.5,"decel_max":3.0,"headway":1.5,"lane_margin":0.3,"lookahead":80.0,"min_gap":1.0},"off_bin":"nearest","plan_period":0.1,"planner":{"a0":0.1,"a1":0.2,"a2":0.5,"clearance_half_distance":20.0,"fallback_decel_max":9.0,"fallback_margin":2.0,"heading_weight":0.3,"sample_step":0.25},"prediction":{"enabled":true,"gate":"reach","horizon":3.0,"model":"lane_following","reach_margin":3.0,"step":0.5},"rasterize_full":false,"recovery":{"attempts":3,"clearance":0.3,"distance":4.0,"enabled":true,"progress":10.0,"speed":1.0,"traffic_range":20.0,"wait":2.0},"reference_offset":{"closing_speed":0.5,"horizon":6.0,"max_offset":4.0,"mode":"avoid","offset_step":0.25,"sample_step":0.5},"reference_window":{"ahead_margin":20.0,"ahead_speed":15.0,"behind":10.0},"seed":1,"sensor":{"angular_resolution":0.004363323129985824,"fov":6.283185307179586,"grid_size":800,"mode":"map","mount_x":1.04,"mount_y":0.0,"noise_std":0.0,"range":100.0,"resolution":0.25},"snapshot_every":20,"speed_policy":{"brake_jerk_max":10.0,"comfort_accel":1.5,"comfort_decel":2.0,"creep_speed":1.0,"jerk_max":3.0,"lateral_accel_max":2.0,"mode":"adaptive","preview_time":2.0,"rear_accel":3.0,"rear_range":30.0,"search_step":0.5,"stop_margin":2.0,"time_gap":1.5},"threads":1,"traffic":{"accel_max":1.0,"decel_max":2.0,"headway":1.5,"lookahead":60.0,"min_gap":1.0,"mode":"recorded","period":0.1},"vehicle":{"a_max":11.5,"accel_max":3.0,"accel_time_constant":0.0,"commonroad_type":2,"cornering_front":80000.0,"cornering_rear":80000.0,"decel_max":8.0,"kinematic_below":1.0,"kinematic_only":false,"length":4.508,"lf":1.1561957064,"lr":1.4227170936,"mass":1400.0,"model":"ks","speed_gain":1.0,"speed_max":50.8,"speed_min":-13.6,"steer_max":1.066,"steer_rate_max":0.4,"steer_time_constant":0.05,"step":0.001,"v_switch":7.319,"width":1.61,"yaw_inertia":2400.0}},"cpu":"AMD EPYC","flags":" -O3 -DNDEBUG","git_sha":"4a5c46aeed8192a1d4d089041d2e9797df801247","seed":1,"simd_level":"vbmi","threads":1} -->
<CommonRoadSolution benchmark_id="KS2:SM1:ZAM_Tutorial-1_1_T-1:2020a">
  <ksTrajectory planningProblem="100">
    <ksState>
      <x>15.000000</x>
      <y>0.000000</y>
      <steeringAngle>0.000000</steeringAngle>
      <velocity>22.000000</velocity>
      <orientation>0.000000</orientation>
      <time>0</time>
    </ksState>
    <ksState>
      <x>17.159743</x>
      <y>-0.035642</y>
      <steeringAngle>-0.040000</steeringAngle>
      <velocity>21.200000</velocity>
      <orientation>-0.016652</orientation>
      <time>1</time>
    </ksState>
    <ksState>
      <x>19.239607</x>
      <y>-0.176026</y>
      <steeringAngle>-0.063523</steeringAngle>
      <velocity>20.540657</velocity>
      <orientation>-0.060881</orientation>
      <time>2</time>
    </ksState>
    <ksState>
      <x>21.257409</x>
      <y>-0.425604</y>
      <steeringAngle>-0.061114</steeringAngle>
      <velocity>20.083062</velocity>
      <orientation>-0.112663</orientation>
      <time>3</time>
    </ksState>
    <ksState>
      <x>23.208919</x>
      <y>-0.767898</y>
      <steeringAngle>-0.059321</steeringAngle>
      <velocity>19.503704</velocity>
      <orientation>-0.162643</orientation>
      <time>4</time>
    </ksState>
  </ksTrajectory>
</CommonRoadSolution>
