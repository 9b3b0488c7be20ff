"""Builders of the cell's MuJoCo model (`mujoco.MjSpec`): what exists and where, before anything runs.

Nothing here touches an `MjData`; the runtime handles (`heapseg.cell.robot.Robot`,
`heapseg.cell.tools.ToolRack`, `heapseg.cell.sensor.RangeSensor`) find what these modules built by name.
"""
