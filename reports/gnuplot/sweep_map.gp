# msk-report figure "sweep_map_*": success over the start offsets for one feedback kind, tilt
# and tilt direction. data: x, y (mm, the peg's bottom-face centre at the start), half (mm,
# 0.45 of the lattice step), outcome (1 inserted, 0 not inserted, 2 no trial: start not
# reached or approach failed). Circles: the hole's mouth (radius R about the hole axis) and
# the paper's boundary, where the lowest rim point projects onto the mouth's edge (radius R
# about -r cos(tilt) d). ref_x, ref_y: the shipped start, drawn when has_ref.
load 'style.gp'
set size ratio -1
set xlabel 'start x of the bottom-face centre (mm, hole frame)'
set ylabel 'start y (mm)'
set title title_text font ',13'
set key outside right top vertical
set object 1 circle at 0,0 size R front fs empty border lc rgb '#000000' lw 2
set object 2 circle at bx,by size R front fs empty border lc rgb '#0072B2' lw 2 dt 2
set xrange [xmin:xmax]
set yrange [ymin:ymax]
plot data using 1:($4 == 1 ? $2 : NaN):3:3 with boxxyerror fs solid 0.85 lc rgb '#009E73' title 'inserted', \
     data using 1:($4 == 0 ? $2 : NaN):3:3 with boxxyerror fs solid 0.85 lc rgb '#D55E00' title 'not inserted', \
     data using 1:($4 == 2 ? $2 : NaN):3:3 with boxxyerror fs solid 0.5 lc rgb '#8c8c8c' title 'not reached', \
     NaN with lines lc rgb '#000000' lw 2 title 'hole mouth', \
     NaN with lines lc rgb '#0072B2' lw 2 dt 2 title 'lowest point on the mouth edge', \
     '+' using (has_ref ? ref_x : NaN):(ref_y) every ::0::0 with points pt 3 ps 2.5 lw 2 lc rgb '#000000' title (has_ref ? 'shipped start' : '')
