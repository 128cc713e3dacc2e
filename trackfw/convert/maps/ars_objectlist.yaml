# Continental ARS object list as exported by a CAN logger into one wide CSV table:
# one row per radar cycle, object slot N in the columns aObject[N].<group>.<signal>.
#   trackfw-convert objectlist export.csv OUT_DIR --map ars
# Copy this file and edit the column names if your logger's DBC names the signals
# differently; trackfw-convert names the first column it cannot find.
time: {column: tTimestamp, unit: us}           # logger time stamp, microseconds
slots: 'aObject\[(\d+)\]\.'                    # group 1: the slot index, kept as object_id
fields:
  x:  {column: 'aObject[{slot}].Kinematic.fDistX', unit: m}      # longitudinal, forward
  y:  {column: 'aObject[{slot}].Kinematic.fDistY', unit: m}      # lateral, left (ISO 8855)
  vx: {column: 'aObject[{slot}].Kinematic.fVrelX', unit: m/s}    # relative velocity
  vy: {column: 'aObject[{slot}].Kinematic.fVrelY', unit: m/s}
extra:
  exist_prob: {column: 'aObject[{slot}].Attributes.fProbOfExist'}
empty:                                         # a slot not in use: maintenance state 0
  column: 'aObject[{slot}].General.eMaintenanceState'
  values: [0]
sensor:
  name: radar
  kind: radar
  rate_hz: 15.0                                # ARS 308: ~66 ms cycle
  fov_deg: [-28.0, 28.0]                       # ARS 308 far range; widen for near range
  max_range_m: 200.0
  velocity: relative                           # VrelX/VrelY: relative velocity in ego axes
odometry:                                      # the ego's own CAN signals in the same table
  speed: {column: fEgoSpeed, unit: m/s}
  yaw_rate: {column: fEgoYawRate, unit: deg/s}
