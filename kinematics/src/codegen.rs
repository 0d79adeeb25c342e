//! Rust code generation for the `robot!` macro: each [`Program`] printed as a straight-line
//! function with no allocation and no branching on the robot.
//!
//! Every graph node becomes one `let`; the chain of binary operations a sum or product was
//! lowered to is printed as one expression whose left-to-right evaluation performs exactly the
//! tape's operations in the tape's order, so generated code and tape agree bit for bit.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::description::{JointKind, RobotDescription, TaskKind};
use crate::kinematics::{derivatives_len, pose_len};
use crate::model::{MAX_ORDER, SymbolicModel};
use crate::schedule::{Instr, Operand, Program, Reg};

/// What the macro asks for.
#[derive(Debug, Clone)]
pub struct CodegenOptions {
    /// Visibility of the generated type, e.g. `pub`.
    pub vis: TokenStream,
    /// Name of the generated type.
    pub name: Ident,
    /// Path of the `trajgen` crate in the using crate, e.g. `::trajgen`.
    pub krate: TokenStream,
    /// Highest derivative order to generate (0..=3).
    pub max_order: usize,
    /// File name shown in the generated docs.
    pub source_label: String,
}

/// Generate the type, its inherent functions and its `Kinematics` implementation.
pub fn robot_tokens(desc: &RobotDescription, options: &CodegenOptions) -> TokenStream {
    let mut model = SymbolicModel::new(desc);
    let (n_joints, m_task) = (desc.dof(), desc.task.dim());
    let (n, m) = (int(n_joints), int(m_task));
    let CodegenOptions {
        vis,
        name,
        krate,
        source_label,
        ..
    } = options;
    let max_order = options.max_order.min(MAX_ORDER);

    let mut functions = Vec::new();
    for order in 0..=max_order {
        let outputs = model.derivative_outputs(order);
        let program = Program::schedule(&model.graph, n_joints, &outputs);
        let what = [
            "the task vector",
            "the task vector and its Jacobian",
            "the task vector, Jacobian and second-derivative tensor (unique entries)",
            "the task vector, Jacobian, second- and third-derivative tensors (unique entries)",
        ][order];
        let doc = format!(
            "Evaluate {what} at `q`, in the flat layout of `trajgen::kinematics::kinematics`."
        );
        let fname = format_ident!("order{}", order);
        functions.push(function(
            &program,
            &fname,
            &doc,
            derivatives_len(m_task, n_joints, order),
            order <= 1,
        ));
    }
    let pose_outputs = model.pose_outputs();
    let pose_program = Program::schedule(&model.graph, n_joints, &pose_outputs);
    let pose_doc = " Evaluate the tool position, rotation (row-major) and geometric Jacobian (6×n, row-major) at `q`.";
    let pose_fn = function(
        &pose_program,
        &format_ident!("pose"),
        pose_doc,
        pose_len(n_joints),
        false,
    );

    let robot_name = &desc.name;
    let task = match desc.task {
        TaskKind::Position => quote!(#krate::TaskKind::Position),
        TaskKind::Pose => quote!(#krate::TaskKind::Pose),
    };
    let limits = desc.joints.iter().map(|j| {
        let l = &j.limits;
        let position = match l.position {
            Some([lo, hi]) => {
                let (lo, hi) = (signed_lit(lo), signed_lit(hi));
                quote!(::core::option::Option::Some([#lo, #hi]))
            }
            None => quote!(::core::option::Option::None),
        };
        let opt = |v: Option<f64>| match v {
            Some(x) => {
                let x = signed_lit(x);
                quote!(::core::option::Option::Some(#x))
            }
            None => quote!(::core::option::Option::None),
        };
        let (v, a, jk) = (opt(l.velocity), opt(l.acceleration), opt(l.jerk));
        quote!(#krate::kinematics::description::JointLimits { position: #position, velocity: #v, acceleration: #a, jerk: #jk })
    });
    let joint_names = desc.joints.iter().map(|j| j.name.as_str());
    let home = match &desc.home {
        Some(h) => {
            let values = h.iter().map(|&v| signed_lit(v));
            quote!(::core::option::Option::Some([#(#values),*]))
        }
        None => quote!(::core::option::Option::None),
    };
    let cartesian = match &desc.cartesian_limits {
        Some(c) => {
            let list = |v: &Option<Vec<f64>>| match v {
                Some(v) => {
                    let values = v.iter().map(|&x| signed_lit(x));
                    quote!(::core::option::Option::Some(::std::vec![#(#values),*]))
                }
                None => quote!(::core::option::Option::None),
            };
            let (v, a, jk, norm) = (
                list(&c.velocity),
                list(&c.acceleration),
                list(&c.jerk),
                c.norm,
            );
            quote! {
                static LIMITS: ::std::sync::LazyLock<#krate::kinematics::description::CartesianLimits> =
                    ::std::sync::LazyLock::new(|| #krate::kinematics::description::CartesianLimits {
                        velocity: #v, acceleration: #a, jerk: #jk, norm: #norm,
                    });
                ::core::option::Option::Some(&*LIMITS)
            }
        }
        None => quote!(::core::option::Option::None),
    };
    let joint_list: String = desc
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let kind = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            };
            format!("q{} = {} ({kind})", i + 1, j.name)
        })
        .collect::<Vec<_>>()
        .join(", ");
    let type_doc = format!(
        " Kinematics of {robot_name}, generated by `robot!` from `{source_label}`: {n} joints ({joint_list}), {} task.",
        desc.task.as_str()
    );
    let dispatch = (0..=max_order).map(|order| {
        let f = format_ident!("order{}", order);
        let o = int(order);
        quote!(#o => match out.as_mut_slice().try_into() {
            ::core::result::Result::Ok(out) => Self::#f(q, out),
            ::core::result::Result::Err(_) => ::core::panic!("{}: derivative buffer sized for another robot", Self::NAME),
        },)
    });
    let lengths: Vec<usize> = (0..=MAX_ORDER)
        .map(|o| derivatives_len(m_task, n_joints, o))
        .collect();
    let len_doc = format!(" Flat output lengths of `order0` … `order3`: {lengths:?}.");
    let max_order_lit = int(max_order);
    let length_lits = lengths.iter().map(|&l| int(l));

    quote! {
        #[doc = #type_doc]
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
        #vis struct #name;

        impl #name {
            /// Robot name from the description.
            pub const NAME: &'static str = #robot_name;
            /// Number of joints.
            pub const DOF: usize = #n;
            /// Number of task coordinates.
            pub const TASK_DIM: usize = #m;
            /// What the task vector holds.
            pub const TASK: #krate::TaskKind = #task;
            /// Highest derivative order generated.
            pub const MAX_ORDER: usize = #max_order_lit;
            #[doc = #len_doc]
            pub const OUTPUT_LEN: [usize; 4] = [#(#length_lits),*];
            /// Joint limits from the description.
            pub const JOINT_LIMITS: [#krate::kinematics::description::JointLimits; #n] = [#(#limits),*];
            /// Joint names from the description.
            pub const JOINT_NAMES: [&'static str; #n] = [#(#joint_names),*];
            /// Home configuration from the description (`home = [...]`), if it gives one.
            pub const HOME: ::core::option::Option<[f64; #n]> = #home;

            /// The task vector at `q`.
            #[inline]
            pub fn task_value(q: &[f64; #n]) -> [f64; #m] {
                let mut out = [0.0; #m];
                Self::order0(q, &mut out);
                out
            }

            #(#functions)*

            #pose_fn
        }

        impl #krate::Kinematics for #name {
            fn name(&self) -> &str {
                Self::NAME
            }

            fn dof(&self) -> usize {
                #n
            }

            fn task(&self) -> #krate::TaskKind {
                Self::TASK
            }

            fn joint_limits(&self) -> &[#krate::kinematics::description::JointLimits] {
                &Self::JOINT_LIMITS
            }

            fn joint_name(&self, j: usize) -> &str {
                Self::JOINT_NAMES[j]
            }

            fn cartesian_limits(&self) -> ::core::option::Option<&#krate::kinematics::description::CartesianLimits> {
                #cartesian
            }

            fn home(&self) -> ::core::option::Option<&[f64]> {
                match &Self::HOME {
                    ::core::option::Option::Some(h) => ::core::option::Option::Some(h),
                    ::core::option::Option::None => ::core::option::Option::None,
                }
            }

            fn evaluate(&self, q: &[f64], out: &mut #krate::TaskDerivatives) {
                let ::core::result::Result::Ok(q) = <&[f64; #n]>::try_from(q) else {
                    ::core::panic!("{}: expected {} joint values, got {}", Self::NAME, #n, q.len())
                };
                match out.order() {
                    #(#dispatch)*
                    order => ::core::panic!("{}: derivatives of order {} were not generated", Self::NAME, order),
                }
            }

            fn pose(&self, q: &[f64], out: &mut #krate::PoseData) {
                let ::core::result::Result::Ok(q) = <&[f64; #n]>::try_from(q) else {
                    ::core::panic!("{}: expected {} joint values, got {}", Self::NAME, #n, q.len())
                };
                match out.as_mut_slice().try_into() {
                    ::core::result::Result::Ok(out) => Self::pose(q, out),
                    ::core::result::Result::Err(_) => ::core::panic!("{}: pose buffer sized for another robot", Self::NAME),
                }
            }
        }
    }
}

/// One straight-line function `fn name(q: &[f64; n], out: &mut [f64; len])`.
pub fn function(
    program: &Program,
    name: &Ident,
    doc: &str,
    len: usize,
    inline: bool,
) -> TokenStream {
    let n = int(program.dof);
    let len = int(len);
    let mut names: HashMap<Reg, TokenStream> = HashMap::new();
    let mut pending: HashMap<Reg, TokenStream> = HashMap::new();
    let mut body = Vec::new();
    let instrs = &program.instrs;
    let mut k = 0;
    let mut temp = 0usize;
    let mut temps: Vec<Ident> = Vec::new();
    let mut leaves = Vec::new();
    // Each output is written as soon as its value is known, so values do not stay live (and
    // spill) until the end of a long function.
    let mut slots: HashMap<Reg, Vec<usize>> = HashMap::new();
    let mut stores = Vec::new();
    for (k, o) in program.outputs.iter().enumerate() {
        match *o {
            Operand::Reg(r) => slots.entry(r).or_default().push(k),
            Operand::Const(c) => {
                let (k, c) = (int(k), signed_lit(c));
                stores.push(quote!(out[#k] = #c;));
            }
        }
    }
    let store = |r: Reg, value: &TokenStream, into: &mut Vec<TokenStream>| {
        for &k in slots.get(&r).into_iter().flatten() {
            let k = int(k);
            into.push(quote!(out[#k] = #value;));
        }
    };
    while k < instrs.len() {
        let r = k as Reg;
        // Joint leaves: named after the joint (1-based, like the DH table).
        match instrs[k] {
            Instr::Sin(j) if matches!(instrs.get(k + 1), Some(Instr::Cos(j2)) if *j2 == j) => {
                let (s, c) = (format_ident!("s{}", j + 1), format_ident!("c{}", j + 1));
                let idx = int(j as usize);
                leaves.push(quote!(let (#s, #c) = q[#idx].sin_cos();));
                store(r, &quote!(#s), &mut stores);
                store(r + 1, &quote!(#c), &mut stores);
                names.insert(r, quote!(#s));
                names.insert(r + 1, quote!(#c));
                k += 2;
                continue;
            }
            Instr::Sin(j) | Instr::Cos(j) | Instr::Q(j) => {
                let idx = int(j as usize);
                let (id, call) = match instrs[k] {
                    Instr::Sin(_) => (format_ident!("s{}", j + 1), quote!(q[#idx].sin())),
                    Instr::Cos(_) => (format_ident!("c{}", j + 1), quote!(q[#idx].cos())),
                    _ => (format_ident!("q{}", j + 1), quote!(q[#idx])),
                };
                leaves.push(quote!(let #id = #call;));
                store(r, &quote!(#id), &mut stores);
                names.insert(r, quote!(#id));
                k += 1;
                continue;
            }
            _ => {}
        }
        let mut get = |x: Reg| -> TokenStream {
            pending
                .remove(&x)
                .or_else(|| names.get(&x).cloned())
                .unwrap_or_else(|| quote!(0.0))
        };
        let expr = match instrs[k] {
            Instr::Add(a, b) => {
                let (a, b) = (get(a), get(b));
                quote!(#a + #b)
            }
            Instr::Sub(a, b) => {
                let (a, b) = (get(a), get(b));
                quote!(#a - #b)
            }
            Instr::Mul(a, b) => {
                let (a, b) = (get(a), get(b));
                quote!(#a * #b)
            }
            Instr::Div(a, b) => {
                let (a, b) = (get(a), get(b));
                quote!(#a / #b)
            }
            Instr::Recip(a) => {
                let a = get(a);
                quote!(1.0 / #a)
            }
            Instr::Neg(a) => {
                let a = get(a);
                quote!(-#a)
            }
            Instr::Scale(a, c) => {
                let (a, c) = (get(a), signed_lit(c));
                quote!(#c * #a)
            }
            Instr::AddScaled(acc, a, c) => {
                let (acc, a, c) = (get(acc), get(a), lit(c));
                quote!(#acc + #c * #a)
            }
            Instr::SubScaled(acc, a, c) => {
                let (acc, a, c) = (get(acc), get(a), lit(c));
                quote!(#acc - #c * #a)
            }
            Instr::AddConst(a, c) => {
                let a = get(a);
                if c < 0.0 {
                    let c = lit(-c);
                    quote!(#a - #c)
                } else {
                    let c = lit(c);
                    quote!(#a + #c)
                }
            }
            Instr::Sqrt(a) => {
                let a = get(a);
                quote!(#a.sqrt())
            }
            Instr::Atan2(y, x) => {
                let (y, x) = (get(y), get(x));
                quote!(#y.atan2(#x))
            }
            // Typed: the constant may be the receiver of a method (`0.0.atan2(x)` is ambiguous).
            Instr::Const(c) => {
                let c = signed_lit(c);
                quote!((#c as f64))
            }
            Instr::Q(_) | Instr::Sin(_) | Instr::Cos(_) => unreachable!("leaves handled above"),
        };
        if program.is_node[k] {
            let t = format_ident!("t{}", temp);
            temp += 1;
            body.push(quote!(#t = #expr;));
            store(r, &quote!(#t), &mut body);
            temps.push(t.clone());
            names.insert(r, quote!(#t));
        } else {
            pending.insert(r, expr);
        }
        k += 1;
    }
    let attr = if inline { quote!(#[inline]) } else { quote!() };
    let q_param = if instrs.is_empty() {
        quote!(_q)
    } else {
        quote!(q)
    };
    // Temporaries are declared together, assigned once each below: a `let` per temporary
    // would nest thousands of scopes, which overflows the stack of debug-info generation.
    let declare = if temps.is_empty() {
        quote!()
    } else {
        let count = int(temps.len());
        quote!(let [#(#temps),*]: [f64; #count];)
    };
    quote! {
        #[doc = #doc]
        #attr
        pub fn #name(#q_param: &[f64; #n], out: &mut [f64; #len]) {
            #(#leaves)*
            #(#stores)*
            #declare
            #(#body)*
        }
    }
}

/// A float literal for a non-negative constant: the shortest text that reads back exactly, or
/// the name of the `core::f64::consts` constant it equals.
fn lit(x: f64) -> TokenStream {
    use std::f64::consts as c;
    let named: [(f64, &str); 18] = [
        (c::PI, "PI"),
        (c::TAU, "TAU"),
        (c::FRAC_PI_2, "FRAC_PI_2"),
        (c::FRAC_PI_3, "FRAC_PI_3"),
        (c::FRAC_PI_4, "FRAC_PI_4"),
        (c::FRAC_PI_6, "FRAC_PI_6"),
        (c::FRAC_PI_8, "FRAC_PI_8"),
        (c::FRAC_1_PI, "FRAC_1_PI"),
        (c::FRAC_2_PI, "FRAC_2_PI"),
        (c::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
        (c::SQRT_2, "SQRT_2"),
        (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (c::E, "E"),
        (c::LOG2_E, "LOG2_E"),
        (c::LOG10_E, "LOG10_E"),
        (c::LN_2, "LN_2"),
        (c::LN_10, "LN_10"),
        (c::LOG2_10, "LOG2_10"),
    ];
    if let Some((_, name)) = named.iter().find(|(v, _)| *v == x) {
        let id = Ident::new(name, Span::call_site());
        return quote!(::core::f64::consts::#id);
    }
    let l = Literal::f64_unsuffixed(x);
    quote!(#l)
}

fn signed_lit(x: f64) -> TokenStream {
    if x < 0.0 {
        let l = lit(-x);
        quote!(-#l)
    } else {
        lit(x)
    }
}

/// An unsuffixed integer literal (`3`, not `3usize`).
fn int(x: usize) -> Literal {
    Literal::usize_unsuffixed(x)
}
