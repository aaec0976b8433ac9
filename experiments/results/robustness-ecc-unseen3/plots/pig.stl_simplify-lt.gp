set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/pig.stl_simplify-lt.png'
set title 'BER against simplify-lt level: pig.stl'
set xlabel '% of the faces removed (Lindstrom-Turk, CGAL)'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.yxbiQMlNos/plots/pig.stl_simplify-lt.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.yxbiQMlNos/plots/pig.stl_simplify-lt.dat' index 1 with linespoints lw 2 title 'surface-private (perceptual)'
