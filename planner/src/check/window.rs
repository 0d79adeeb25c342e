//! The last few rows of the current run of good rows: all the stencils ever see.

/// How many rows the longest stencil spans (a joint interval with its two neighbouring
/// samples).
pub(super) const SPAN: usize = 4;

/// The last [`SPAN`] rows of a run of consecutive finite rows with increasing time, oldest
/// first, each with its sample index. Row buffers are reused: pushing allocates nothing once
/// the window has been full.
#[derive(Debug, Clone, Default)]
pub(super) struct Window {
    rows: Vec<Vec<f64>>,
    index: [usize; SPAN],
    start: usize,
    len: usize,
}

impl Window {
    /// Number of rows held (0 to [`SPAN`]).
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Forget every row (a run ended).
    pub(super) fn clear(&mut self) {
        self.len = 0;
        self.start = 0;
    }

    fn slot(&self, i: usize) -> usize {
        (self.start + i) % SPAN
    }

    /// Append `row` (sample `index`), dropping the oldest row if the window is full.
    pub(super) fn push(&mut self, index: usize, row: &[f64]) {
        if self.len == SPAN {
            self.start = (self.start + 1) % SPAN;
            self.len -= 1;
        }
        let s = self.slot(self.len);
        self.len += 1;
        if self.rows.len() <= s {
            self.rows.resize_with(s + 1, Vec::new);
        }
        self.index[s] = index;
        let buf = &mut self.rows[s];
        buf.clear();
        buf.extend_from_slice(row);
    }

    /// Row `i` (0 = oldest held).
    pub(super) fn row(&self, i: usize) -> &[f64] {
        &self.rows[self.slot(i)]
    }

    /// Sample index of row `i`.
    pub(super) fn index(&self, i: usize) -> usize {
        self.index[self.slot(i)]
    }

    /// Time of row `i`.
    pub(super) fn t(&self, i: usize) -> f64 {
        self.row(i)[0]
    }

    /// Value of row `i`, column `col`.
    pub(super) fn get(&self, i: usize, col: usize) -> f64 {
        self.row(i)[col]
    }
}
