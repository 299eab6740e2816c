//! The model's interface is `variables.toml`; the layer's generator writes the model
//! descriptions, the value-reference table and the bindings from it.

fn main() {
    fmu_build::build("variables.toml", "Counter");
}
