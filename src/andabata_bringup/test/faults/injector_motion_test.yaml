# fault_injector.test, second injector: sim seconds since the first nonzero motion/cmd_vel,
# which the test sends from 2.0 s of its clock on (zero before)
start_on: cmd_vel
faults:
- {action: drop, topic: gps/fix, start: 1.0, duration: 1.0}
