//! The `robot!` macro: reads a DH table (TOML) or a URDF at compile time and generates a type
//! with specialised forward kinematics, Jacobian and second/third derivative tensors.
//!
//! ```text
//! trajgen::robot!(pub struct Scorbot from "robots/scorbot.toml");
//! trajgen::robot!(pub struct Ur5 from "robots/ur5.urdf", tip = "tool0");
//! ```
//!
//! The path is relative to the using crate's `CARGO_MANIFEST_DIR`. Options after the path:
//! `tip = "LINK"` (URDF tool link), `task = "position" | "pose"`, `max_order = 0..=3`
//! (default 3). The crate is rebuilt when the robot file changes, and every problem in the
//! file is a compile error at the macro call naming the file, the line and what is wrong.

use std::path::PathBuf;

use proc_macro::TokenStream;
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitInt, LitStr, Token, Visibility};
use trajgen_kinematics::codegen::{CodegenOptions, robot_tokens};
use trajgen_kinematics::description::{LoadOptions, RobotDescription, TaskKind};

mod kw {
    syn::custom_keyword!(from);
}

struct RobotInput {
    vis: Visibility,
    name: Ident,
    path: LitStr,
    tip: Option<LitStr>,
    task: Option<(LitStr, TaskKind)>,
    max_order: usize,
}

impl Parse for RobotInput {
    fn parse(input: ParseStream<'_>) -> syn::Result<RobotInput> {
        let vis: Visibility = input.parse()?;
        input.parse::<Token![struct]>()?;
        let name: Ident = input.parse()?;
        input.parse::<kw::from>()?;
        let path: LitStr = input.parse()?;
        let mut out = RobotInput {
            vis,
            name,
            path,
            tip: None,
            task: None,
            max_order: 3,
        };
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "tip" => out.tip = Some(input.parse()?),
                "task" => {
                    let lit: LitStr = input.parse()?;
                    let task = match lit.value().as_str() {
                        "position" => TaskKind::Position,
                        "pose" => TaskKind::Pose,
                        other => {
                            return Err(syn::Error::new(
                                lit.span(),
                                format!(
                                    "unknown task \"{other}\" (expected \"position\" or \"pose\")"
                                ),
                            ));
                        }
                    };
                    out.task = Some((lit, task));
                }
                "max_order" => {
                    let lit: LitInt = input.parse()?;
                    let order: usize = lit.base10_parse()?;
                    if order > 3 {
                        return Err(syn::Error::new(
                            lit.span(),
                            "max_order must be 0, 1, 2 or 3",
                        ));
                    }
                    out.max_order = order;
                }
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!("unknown option `{other}` (expected `tip`, `task` or `max_order`)"),
                    ));
                }
            }
        }
        Ok(out)
    }
}

/// Generate a robot type from a DH table (`.toml`) or URDF (`.urdf`) file.
///
/// See the crate documentation for the syntax.
#[proc_macro]
pub fn robot(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as RobotInput);
    match expand(&input) {
        Ok(tokens) => tokens.into(),
        Err(err) => err.to_compile_error().into(),
    }
}

fn expand(input: &RobotInput) -> syn::Result<proc_macro2::TokenStream> {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let relative = input.path.value();
    let path = manifest_dir.join(&relative);
    let options = LoadOptions {
        tip: input.tip.as_ref().map(LitStr::value),
        task: input.task.as_ref().map(|t| t.1),
    };
    let desc = RobotDescription::from_file(&path, &options).map_err(|e| {
        // Name the file as the user wrote it, not the absolute path.
        let shown = trajgen_kinematics::description::DescriptionError {
            file: PathBuf::from(&relative),
            ..e
        };
        let span = match shown.kind {
            trajgen_kinematics::description::ErrorKind::TipNotFound => {
                input.tip.as_ref().map_or(input.path.span(), LitStr::span)
            }
            _ => input.path.span(),
        };
        syn::Error::new(span, shown.to_string())
    })?;
    let vis = &input.vis;
    let options = CodegenOptions {
        vis: quote!(#vis),
        name: input.name.clone(),
        krate: quote!(::trajgen),
        max_order: input.max_order,
        source_label: relative,
    };
    let generated = robot_tokens(&desc, &options);
    let tracked = path.to_string_lossy().into_owned();
    Ok(quote! {
        #generated
        // Rebuild when the robot file changes.
        const _: &str = ::core::include_str!(#tracked);
    })
}
