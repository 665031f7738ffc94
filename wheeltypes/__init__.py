"""The wheel types: each one module implementing `omniwheel.wheel.wheeltype.WheelType`,
named in `omniwheel.wheel.registry`.

The three in-plane omni types share their carrier, brackets between hub plates
(`omniwheel.wheeltypes.in_plane`), and differ in their ring of rollers; mecanum
holds its leaning rollers between two bent side plates.  A type's module chooses
which of the stages' functions make its parts and run its checks; the stages
themselves never ask which type they are building.
"""
