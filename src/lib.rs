#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod approach;
pub mod catalogue;
pub mod catalogues;
pub mod dataset;
pub mod disagree;
pub mod domain;
pub mod error;
pub mod evidence;
pub mod experiment;
pub mod failure;
pub mod figures;
pub mod hands;
pub mod knowledge;
pub mod listing;
pub mod ontology;
pub mod outcomes;
pub mod output;
pub mod policy;
pub mod quality_report;
pub mod report;
pub mod rules;
pub mod served;
pub mod session;
pub mod setting;
pub mod shape_rule;
pub mod simulation;
pub mod store;
pub mod verify;
pub mod world;

pub use error::Error;
