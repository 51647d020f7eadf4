//! Stage `backbone`: the critical backbone of one network drawn at γ_c (the table behind the
//! `backbone` figure). Inputs: the network's generate task and its rigidity task (whose
//! `backbone.parquet` holds the dual tension per segment). One row per segment: its end points
//! at the affine state F(γ_c) (the cone program's positions are not kept; at γ_c the backbone
//! is straight and taut, the rest is drawn where the affine map puts it), its tension over the
//! largest, and whether it is taut (`conic::rigidity::taut_indices`, the rigidity stage's rule). 3D networks are
//! projected on the shear plane, every segment kept.

use anyhow::{Context, Result};
use polars::prelude::{Column, DataFrame};

use super::network_task::load;
use super::view::start_and_vector;
use crate::conic::rigidity::taut_indices;
use crate::io::parquet::read;
use crate::io::schema::col;
use crate::mechanics::Deformation;
use crate::pipeline::stage::{Stage, TaskCtx};

pub struct Backbone;

impl Stage for Backbone {
    fn name(&self) -> &str {
        "backbone"
    }

    fn version(&self) -> u32 {
        1
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let rigidity = &inputs[1];
        let f = |c: &str| -> Result<f64> {
            let v = rigidity
                .column(c)?
                .cast(&polars::prelude::DataType::Float64)?;
            v.f64()?
                .get(0)
                .with_context(|| format!("backbone {}: the rigidity row has no {c}", info.network))
        };
        let gamma = f(col::DIRECTION)? * f(col::GAMMA_C_TENSION)?;
        let path = ctx.input_files[1].join("backbone.parquet");
        let (table, _) = read(&path)?;
        let tension: Vec<f64> = table
            .column(col::TENSION)?
            .f64()?
            .iter()
            .map(|t| t.unwrap_or(0.0))
            .collect();
        anyhow::ensure!(
            tension.len() == net.segments.len(),
            "{}: {} tensions for {} segments",
            path.display(),
            tension.len(),
            net.segments.len()
        );
        let max = tension.iter().cloned().fold(0.0, f64::max);
        let def = Deformation::shear(gamma);
        let (mut x0, mut y0, mut x1, mut y1) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for i in 0..net.segments.len() {
            let [a, seg] = start_and_vector(&net, &def, &[], i);
            x0.push(a[0]);
            y0.push(a[1]);
            x1.push(a[0] + seg[0]);
            y1.push(a[1] + seg[1]);
        }
        let n = tension.len();
        let share: Vec<f64> = tension
            .iter()
            .map(|t| if max > 0.0 { t / max } else { 0.0 })
            .collect();
        let mut taut = vec![false; n];
        taut_indices(&tension)
            .into_iter()
            .for_each(|i| taut[i] = true);
        let fiber: Vec<u32> = net.segments.iter().map(|s| s.fiber).collect();
        let cols = vec![
            Column::new(col::SET.into(), vec![info.set.as_str(); n]),
            Column::new(col::ARCH.into(), vec![info.arch.as_str(); n]),
            Column::new(col::GAMMA.into(), vec![gamma; n]),
            Column::new(col::FIBER.into(), fiber),
            Column::new("x0".into(), x0),
            Column::new("y0".into(), y0),
            Column::new("x1".into(), x1),
            Column::new("y1".into(), y1),
            Column::new(col::TENSION.into(), share),
            Column::new("taut".into(), taut),
        ];
        Ok(DataFrame::new(n, cols)?)
    }
}
