set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/triceratops.off_cluster.png'
set title 'BER against cluster level: triceratops.off'
set xlabel 'target % of the faces removed (grid vertex clustering)'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.yxbiQMlNos/plots/triceratops.off_cluster.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.yxbiQMlNos/plots/triceratops.off_cluster.dat' index 1 with linespoints lw 2 title 'surface-private (perceptual)'
