//! Reading task parameters (a `toml::Table`) with errors that name the key.

use anyhow::{Context, Result, bail};

use crate::pipeline::key::Params;
use crate::sweep::SolverKind;

pub fn f64_of(p: &Params, key: &str) -> Result<f64> {
    match p.get(key) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        Some(v) => bail!("task parameter `{key}` = {v}: expected a number"),
        None => bail!("task parameter `{key}` is missing"),
    }
}

pub fn i64_of(p: &Params, key: &str) -> Result<i64> {
    p.get(key)
        .and_then(toml::Value::as_integer)
        .with_context(|| format!("task parameter `{key}`: expected an integer"))
}

pub fn bool_of(p: &Params, key: &str) -> Result<bool> {
    p.get(key)
        .and_then(toml::Value::as_bool)
        .with_context(|| format!("task parameter `{key}`: expected true or false"))
}

pub fn str_of<'a>(p: &'a Params, key: &str) -> Result<&'a str> {
    p.get(key)
        .and_then(toml::Value::as_str)
        .with_context(|| format!("task parameter `{key}`: expected a string"))
}

/// A minimizer by its name in pipeline.toml.
pub fn solver_of(name: &str) -> Result<SolverKind> {
    Ok(match name {
        "newton" => SolverKind::Newton,
        "lbfgs" => SolverKind::Lbfgs,
        "fire" => SolverKind::Fire,
        other => bail!("task parameter `solver` = {other:?}: expected newton | lbfgs | fire"),
    })
}
