# msk-report figure "robustness_traces": orientation of the last trial with k dysfunctional muscles.
# files, labels: word lists (one data file per k: t, theta_x, theta_y in deg).
load 'style.gp'
set multiplot layout 2,1 margins px_l(80), px_r(110), px_b(62), px_t(16) spacing 0, 26.0 / height
set key outside right top vertical title 'k off' font ',11'
n = words(files)
shade(i) = n > 1 ? (i - 1.0) / (n - 1.0) : 0.0
set palette defined (0 '#08306b', 0.25 '#2171b5', 0.5 '#238b45', 0.75 '#d94801', 1 '#a50f15')
unset colorbox
set cbrange [0:1]
set format x ''
set ylabel 'θ_x (deg)'
plot for [i = 1:n] word(files, i) using 1:2 with lines lw 1.6 lc palette frac shade(i) title word(labels, i)
set format x '%g'
set xlabel 'time (s)'
set ylabel 'θ_y (deg)'
unset key
plot for [i = 1:n] word(files, i) using 1:3 with lines lw 1.6 lc palette frac shade(i) notitle
unset multiplot
