//! The task graph: tasks with their keys, in an order where inputs come first.

use std::collections::HashMap;
use std::fmt::Write;

use anyhow::{Result, bail};

use super::key::{Params, canonical, task_key};
use super::stage::Registry;

/// A unit of work as the planner declares it.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Stable, human-readable identity across runs (the store's `names` index is keyed by it).
    pub name: String,
    /// Stage name (see [`super::stage::Stage::name`]).
    pub stage: String,
    /// Canonical parameters.
    pub params: Params,
    /// Names of the tasks whose outputs this task reads, in the order `run` receives them.
    pub inputs: Vec<String>,
}

/// A task placed in the graph, with everything its key is made of.
#[derive(Clone, Debug)]
pub struct Node {
    pub task: Task,
    pub version: u32,
    pub key: String,
    /// Indices of the input tasks in [`Dag::nodes`].
    pub inputs: Vec<usize>,
    pub input_keys: Vec<String>,
}

impl Node {
    /// Canonical text of the parameters, as recorded in the store.
    pub fn params_text(&self) -> String {
        canonical(&self.task.params)
    }
}

/// Tasks in topological order (every input before the tasks that read it).
#[derive(Clone, Debug)]
pub struct Dag {
    pub nodes: Vec<Node>,
}

impl Dag {
    /// Build the graph: checks that names are unique, inputs exist, there is no cycle and
    /// every stage is registered; then computes the keys.
    pub fn new(tasks: Vec<Task>, registry: &Registry) -> Result<Dag> {
        let mut index = HashMap::new();
        for (i, t) in tasks.iter().enumerate() {
            if index.insert(t.name.clone(), i).is_some() {
                bail!("two tasks are named `{}`", t.name);
            }
        }
        let mut order = Vec::with_capacity(tasks.len());
        let mut mark = vec![0u8; tasks.len()]; // 0 new, 1 on stack, 2 done
        for i in 0..tasks.len() {
            visit(i, &tasks, &index, &mut mark, &mut order)?;
        }
        let mut position = vec![0; tasks.len()];
        for (pos, &i) in order.iter().enumerate() {
            position[i] = pos;
        }
        let mut nodes: Vec<Node> = Vec::with_capacity(tasks.len());
        for &i in &order {
            let task = tasks[i].clone();
            let version = registry.get(&task.stage)?.version();
            let inputs: Vec<usize> = task.inputs.iter().map(|n| position[index[n]]).collect();
            let input_keys: Vec<String> = inputs.iter().map(|&j| nodes[j].key.clone()).collect();
            let key = task_key(&task.stage, version, &task.params, &input_keys);
            nodes.push(Node {
                task,
                version,
                key,
                inputs,
                input_keys,
            });
        }
        Ok(Dag { nodes })
    }

    /// Index of the task with this key.
    pub fn find_key(&self, key: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.key == key)
    }

    /// The tasks matching `target` together with everything they need.
    pub fn closure(&self, target: impl Fn(&Node) -> bool) -> Vec<bool> {
        let mut sel = vec![false; self.nodes.len()];
        for i in (0..self.nodes.len()).rev() {
            if target(&self.nodes[i]) {
                sel[i] = true;
            }
            if sel[i] {
                for &j in &self.nodes[i].inputs {
                    sel[j] = true;
                }
            }
        }
        sel
    }

    /// Text rendering for `fibernet dag`: one line per task with its inputs.
    pub fn render(&self) -> String {
        let mut out = String::new();
        for n in &self.nodes {
            let _ = writeln!(
                out,
                "{}  [{} v{}] {}",
                n.task.name,
                n.task.stage,
                n.version,
                &n.key[..12]
            );
            for i in &n.task.inputs {
                let _ = writeln!(out, "    <- {i}");
            }
        }
        out
    }
}

fn visit(
    i: usize,
    tasks: &[Task],
    index: &HashMap<String, usize>,
    mark: &mut [u8],
    order: &mut Vec<usize>,
) -> Result<()> {
    match mark[i] {
        2 => return Ok(()),
        1 => bail!("the task graph has a cycle through `{}`", tasks[i].name),
        _ => {}
    }
    mark[i] = 1;
    for input in &tasks[i].inputs {
        let Some(&j) = index.get(input) else {
            bail!(
                "task `{}` needs `{input}`, which no task provides",
                tasks[i].name
            );
        };
        visit(j, tasks, index, mark, order)?;
    }
    mark[i] = 2;
    order.push(i);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::stage::{Stage, TaskCtx};
    use polars::prelude::DataFrame;

    struct Noop;
    impl Stage for Noop {
        fn name(&self) -> &str {
            "noop"
        }
        fn version(&self) -> u32 {
            1
        }
        fn run(&self, _: &TaskCtx, _: &[DataFrame]) -> Result<DataFrame> {
            Ok(DataFrame::empty())
        }
    }

    fn task(name: &str, inputs: &[&str]) -> Task {
        Task {
            name: name.into(),
            stage: "noop".into(),
            params: Params::new(),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
        }
    }

    fn registry() -> Registry {
        let mut r = Registry::new();
        r.register(Box::new(Noop));
        r
    }

    #[test]
    fn inputs_come_first_and_keys_chain() {
        let dag = Dag::new(
            vec![task("c", &["b"]), task("b", &["a"]), task("a", &[])],
            &registry(),
        )
        .unwrap();
        let names: Vec<_> = dag.nodes.iter().map(|n| n.task.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "c"]);
        assert_eq!(dag.nodes[2].input_keys, [dag.nodes[1].key.clone()]);
        assert_ne!(dag.nodes[0].key, dag.nodes[1].key);
    }

    #[test]
    fn cycles_missing_inputs_and_duplicates_are_errors() {
        let r = registry();
        assert!(
            Dag::new(vec![task("a", &["b"]), task("b", &["a"])], &r)
                .unwrap_err()
                .to_string()
                .contains("cycle")
        );
        assert!(
            Dag::new(vec![task("a", &["z"])], &r)
                .unwrap_err()
                .to_string()
                .contains("`z`")
        );
        assert!(
            Dag::new(vec![task("a", &[]), task("a", &[])], &r)
                .unwrap_err()
                .to_string()
                .contains("two tasks")
        );
        let mut t = task("a", &[]);
        t.stage = "missing".into();
        assert!(
            Dag::new(vec![t], &r)
                .unwrap_err()
                .to_string()
                .contains("not available")
        );
    }

    #[test]
    fn closure_takes_ancestors_only() {
        let dag = Dag::new(
            vec![task("a", &[]), task("b", &["a"]), task("c", &["a"])],
            &registry(),
        )
        .unwrap();
        assert_eq!(dag.closure(|n| n.task.name == "b"), [true, true, false]);
    }
}
