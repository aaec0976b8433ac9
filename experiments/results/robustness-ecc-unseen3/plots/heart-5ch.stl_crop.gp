set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/heart-5ch.stl_crop.png'
set title 'BER against crop level: heart-5ch.stl'
set xlabel '% of the vertices removed by a random plane'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.yxbiQMlNos/plots/heart-5ch.stl_crop.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.yxbiQMlNos/plots/heart-5ch.stl_crop.dat' index 1 with linespoints lw 2 title 'surface-private (perceptual)'
