//! Drive and vehicle motion: mecanum kinematics (the thesis four, and any layout of 3 to
//! [`MAX_WHEELS`] wheels: [`MecanumLayout`]), twist limits, per-wheel speed control (VEC200),
//! odometry.

mod kinematics;
mod layout;
mod limits;
mod odometry;
mod wheel;

pub use kinematics::{FL, FR, MecanumGeometry, RL, RR, Twist, saturate_wheels};
pub use layout::{
    KinematicsError, MAX_WHEELS, MIN_MECANUM_CONDITIONING, MecanumLayout, RollerHandedness,
    WheelMount, WheelSpeeds,
};
pub use limits::{TwistLimits, TwistRamp, clamp_twist};
pub use odometry::{Odometry, Pose};
pub use wheel::{DriveMode, DriveOutput, WheelDriveParams, WheelSpeedController};
