//! Snapshots of the code `robot!` generates for the workspace robots, pretty-printed, so that a
//! change in the generated kinematics shows up in review as a readable diff.
//!
//! Accept changes with `cargo insta accept` (or `INSTA_UPDATE=always`).

use std::error::Error;
use std::path::Path;

use proc_macro2::Ident;
use quote::quote;
use trajgen::kinematics::codegen::{CodegenOptions, robot_tokens};
use trajgen::{LoadOptions, RobotDescription};

/// The generated code for `robots/<file>`, as the macro would emit it for
/// `robot!(pub struct <name> from "robots/<file>")`, pretty-printed.
fn generated(file: &str, name: &str) -> Result<String, Box<dyn Error>> {
    let label = format!("robots/{file}");
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(&label);
    let desc = RobotDescription::from_file(&path, &LoadOptions::default())?;
    let options = CodegenOptions {
        vis: quote!(pub),
        name: Ident::new(name, proc_macro2::Span::call_site()),
        krate: quote!(::trajgen),
        max_order: 3,
        source_label: label,
    };
    let tokens = robot_tokens(&desc, &options);
    let file: syn::File = syn::parse2(tokens)?;
    Ok(prettyplease::unparse(&file))
}

#[test]
fn scorbot() -> Result<(), Box<dyn Error>> {
    insta::assert_snapshot!("scorbot", generated("scorbot.toml", "Scorbot")?);
    Ok(())
}

#[test]
fn planar2r() -> Result<(), Box<dyn Error>> {
    insta::assert_snapshot!("planar2r", generated("planar2r.toml", "Planar2R")?);
    Ok(())
}
