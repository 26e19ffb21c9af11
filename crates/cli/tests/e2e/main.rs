//! The end-to-end test binary of the `sdu` CLI (one binary, one module per command family).

mod bad_input;
mod common;
mod core;
mod design;
mod golden;
mod hil;
mod identify;
mod improved_drive;
mod improved_strut;
mod improved_unit;
mod io;
mod io_commission;
mod optimise;
mod output;
mod record;
mod replay_hostile;
mod sil;
mod sweep;
mod sweep_parquet;
