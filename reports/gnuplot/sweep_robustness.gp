# msk-report figure "sweep_robustness": success rate over random dysfunction sets per k.
# data: k, success rate (0..1), successes, sets.
load 'style.gp'
set xlabel 'dysfunctional muscles k (random sets)'
set ylabel 'inserted (fraction of the sets)'
set yrange [0:1.15]
set xtics 1
set boxwidth 0.7
set key off
set title title_text font ',13'
plot data using 1:2 with boxes lc rgb '#009E73', \
     data using 1:2:(sprintf('%d/%d', $3, $4)) with labels offset 0,0.8 notitle
