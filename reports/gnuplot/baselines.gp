# msk-report figure "baselines": orientation error per trial, synergy ILC vs the baselines.
# files, labels: word lists (learning-curve files: trial, error, settle, rotate, success, depth);
# levels, level_lts: two-row files (trial, error) of one-trial runs, drawn dashed across in the
# line type of their curve (feedback only: every trial would be the same).
load 'style.gp'
set logscale y
set format y '%g'
set xlabel 'ILC trial'
set ylabel 'mean orientation error, stages 2–3 (deg)'
set key top right
n = words(files)
# gnuplot runs a plot-for body once even over an empty range, so the levels go in by macro.
levelplot = ''
if (words(levels) > 0) { do for [j = 1:words(levels)] { levelplot = levelplot . sprintf(", '%s' using 1:2 with lines lt %s dt 2 notitle", word(levels, j), word(level_lts, j)) } }
plot for [i = 1:n] word(files, i) using 1:2 with lines lt i title word(labels, i) @levelplot, \
     for [i = 1:n] word(files, i) using 1:($5 > 0 ? $2 : NaN) with points lt i pt 7 notitle, \
     for [i = 1:n] word(files, i) using 1:($5 == 0 ? $2 : NaN) with points lt i pt 6 notitle
