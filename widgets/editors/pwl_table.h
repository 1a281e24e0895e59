#pragma once
// The editable (t_s, V) point table of a piecewise-linear waveform: add, insert, remove
// rows; cells are numbers (NumberEdit rules). Read-only mode shows a csv waveform's table.
#include <QWidget>

#include <utility>
#include <vector>

class QTableWidget;
class QPushButton;

namespace sma::ui {

class PwlTable : public QWidget {
    Q_OBJECT
public:
    explicit PwlTable(QWidget* parent = nullptr);
    void setPoints(const std::vector<std::pair<double, double>>& pts);
    // The points; a cell that is not a number gives NaN (the waveform check then names the row).
    std::vector<std::pair<double, double>> points() const;
    void setReadOnly(bool ro);
    int rowCount() const;

signals:
    void edited();

private:
    void addRow();
    void removeRows();
    QTableWidget* table_;
    QPushButton *add_, *remove_;
    bool readOnly_ = false;
    bool filling_ = false;
};

} // namespace sma::ui
