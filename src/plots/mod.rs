//! Figures as SVG: convergence, path views, joint profiles (the paper's Figs. 7-12).
